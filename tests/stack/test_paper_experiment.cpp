// The paper's experiment on cast_arena, and the energy comparison of the two policies.
#include <gtest/gtest.h>

#include <cmath>

#include "mission_worlds.hpp"
#include "stack/sim_runner.hpp"

using namespace morphnav;
using mission::Policy;
using mission::State;

namespace {

using morphnav::testing::castArena;

const stack::RunResult& run(Policy p) {
  static std::optional<stack::RunResult> gf, eo;
  auto& slot = p == Policy::kGroundFirst ? gf : eo;
  if (!slot) {
    stack::RunOptions opt;
    opt.policy = p;
    slot = stack::runSimMission(castArena(), opt);
  }
  return *slot;
}

using Modes = std::vector<std::string>;

TEST(PaperExperiment, GroundFirstDrivesFliesOverTheWallAndDrivesAgain) {
  const auto& r = run(Policy::kGroundFirst);
  ASSERT_EQ(r.outcome, "success");
  ASSERT_EQ(r.goals.size(), 3u);
  EXPECT_EQ(r.goals[0].report.modes, (Modes{"ground"}));
  EXPECT_EQ(r.goals[1].report.modes, (Modes{"transition", "air"}));
  EXPECT_EQ(r.goals[2].report.modes, (Modes{"transition", "ground"}));
  EXPECT_EQ(r.morphs, 2);
  EXPECT_EQ(r.collisions, 0);
  // The state sequence of waypoint 2: morph -> arm -> take off -> fly -> land -> disarm.
  std::vector<State> seq;
  for (const auto& t : r.transitions)
    seq.push_back(t.to);
  const std::vector<State> flight = {State::kMorphingToUas, State::kArming,  State::kTakingOff,
                                     State::kFlying,        State::kLanding, State::kDisarming};
  EXPECT_NE(std::search(seq.begin(), seq.end(), flight.begin(), flight.end()), seq.end());
  // Flew at the profile's take-off altitude: the air distance includes the 1.8 m climb.
  EXPECT_GT(r.goals[1].report.distance_air_m, 1.8 + 4.0);
  // It ended on waypoint 3, in the UGV configuration.
  EXPECT_LT(
      (r.final_position.head<2>() - castArena().scenario().goals[2].position.head<2>()).norm(),
      0.3);
  EXPECT_EQ(r.final_configuration, robot::LocomotionMode::kGround);
}

TEST(PaperExperiment, EnergyOptimalFliesOnlyTheShortHopAndUsesLessEnergy) {
  const auto& gf = run(Policy::kGroundFirst);
  const auto& eo = run(Policy::kEnergyOptimal);
  ASSERT_EQ(eo.outcome, "success");
  EXPECT_EQ(eo.collisions, 0);
  EXPECT_EQ(eo.goals[1].report.modes, (Modes{"ground", "transition", "air"}));
  // Measured on the simulator's battery, not the planner's estimate.
  EXPECT_LT(eo.measuredTotal(), 0.9 * gf.measuredTotal())
      << "energy-optimal " << eo.measuredTotal() << " J vs ground-first " << gf.measuredTotal();
}

TEST(PaperExperiment, PredictionWithinFifteenPercentOfTheBattery) {
  for (Policy p : {Policy::kGroundFirst, Policy::kEnergyOptimal}) {
    const auto& r = run(p);
    const double err = std::abs(r.predictedTotal() - r.measuredTotal()) / r.measuredTotal();
    EXPECT_LT(err, 0.15) << r.policy << ": predicted " << r.predictedTotal() << " J, measured "
                         << r.measuredTotal() << " J";
  }
}

TEST(PaperExperiment, DeterministicForASeed) {
  stack::RunOptions opt;
  opt.seed = 3;
  const auto a = stack::runSimMission(castArena(), opt);
  const auto b = stack::runSimMission(castArena(), opt);
  EXPECT_EQ(a.trajectory_csv, b.trajectory_csv);
  EXPECT_EQ(a.transitions.size(), b.transitions.size());
}

}  // namespace
