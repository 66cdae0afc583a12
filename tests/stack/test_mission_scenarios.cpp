// Every shipped scenario with both policies: all goals reached, no collisions, no failures.
#include <gtest/gtest.h>

#include "stack/sim_runner.hpp"

using namespace morphnav;

namespace {

class EveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenario, BothPoliciesReachEveryGoalWithoutCollisions) {
  stack::MissionWorld world(world::loadBuiltinScenario(GetParam()));
  for (auto policy : {mission::Policy::kGroundFirst, mission::Policy::kEnergyOptimal}) {
    stack::RunOptions opt;
    opt.policy = policy;
    const auto r = stack::runSimMission(world, opt);
    const std::string what = GetParam() + " / " + r.policy;
    EXPECT_EQ(r.outcome, "success") << what;
    ASSERT_EQ(r.goals.size(), world.scenario().goals.size()) << what;
    for (const auto& g : r.goals)
      EXPECT_TRUE(g.report.reached) << what << ": " << g.report.name;
    EXPECT_EQ(r.collisions, 0) << what;
    EXPECT_TRUE(r.sim_failures.empty()) << what;
    EXPECT_FALSE(r.final_armed) << what;
    // Every transition is logged with a reason.
    for (const auto& t : r.transitions)
      EXPECT_FALSE(t.reason.empty()) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryScenario, ::testing::ValuesIn(world::builtinScenarioNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
