// Every shipped scenario with both policies: all goals reached, no collisions, no failures.
#include <algorithm>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "mission_worlds.hpp"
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

namespace {

using morphnav::testing::maxTrajectoryZ;

TEST(FlightHeight, FromAPlatformTopTheFixedHeightIsAboveTheGroundNotAboveThePlatform) {
  // platform, with the robot starting on the 1.2 m top (no ramp) and a goal on the floor: the
  // paper's policy flies at its fixed height above the ground (1.8 m), not 1.8 m above the top
  // (3.0 m, where the level D455 saw no texture within its range and SLAM lost track).
  std::string yaml(world::builtinScenarioYaml("platform"));
  const auto start = yaml.find("position_m: [-3.5, -3.5]");
  ASSERT_NE(start, std::string::npos);
  yaml.replace(start, std::string("position_m: [-3.5, -3.5]").size(), "position_m: [2.0, 0.5]");
  const auto goals = yaml.find("goals:");
  ASSERT_NE(goals, std::string::npos);
  yaml = yaml.substr(0, goals) + "goals:\n  - {name: floor, position_m: [-1.0, 2.0]}\n";
  stack::MissionWorld world(
      world::loadScenario(core::ConfigNode::loadString(yaml, "platform_top_start"), "."));
  stack::RunOptions opt;
  opt.policy = mission::Policy::kGroundFirst;
  const auto r = stack::runSimMission(world, opt);
  EXPECT_EQ(r.outcome, "success");
  EXPECT_EQ(r.collisions, 0);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_GT(r.goals[0].report.distance_air_m, 0.0);  // it flew: no ramp down
  const double z_max = maxTrajectoryZ(r.trajectory_csv);
  EXPECT_GT(z_max, 1.6);
  EXPECT_LT(z_max, 2.1);  // 1.8 m above the floor (+ overshoot), not 3.0 m
}

}  // namespace
