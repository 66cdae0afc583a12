// Every shipped scenario with both policies: all goals reached, no collisions, no failures.
#include <algorithm>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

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
    // The planner's energy against the simulated battery: within 5 % in total, and the morphs
    // (the MCU ramps the joints over the profile's morph time, at the model's servo power).
    EXPECT_NEAR(r.predictedTotal(), r.measuredTotal(), 0.05 * r.measuredTotal()) << what;
    if (r.morphs > 0) {
      EXPECT_NEAR(r.measured_transition_j, r.predicted_transition_j,
                  0.05 * r.predicted_transition_j)
          << what;
    }
    // The trajectory follower (the default), on ground truth (stack::FlightTracking): the flight
    // within 5 cm RMS of its path; every landing within 6 cm of its planned spot, within 3 cm
    // where the spot has little room (every landing in cast_arena is beside its walls).
    const auto& f = r.flight;
    for (double e : f.landing_errors_m)
      EXPECT_LE(e, GetParam() == "cast_arena" ? 0.03 : 0.06) << what;
    if (f.path_samples > 0) {
      EXPECT_LE(f.rms_path_deviation_m, 0.05) << what;
      EXPECT_LE(f.max_path_deviation_m, 0.15) << what;
    }
    // Per flight: no overshoot past the hand-over point beyond 5 cm, and the hold before LAND
    // within +-2 cm in height and +-1 degree in heading.
    for (const auto& fl : f.flights) {
      EXPECT_LE(fl.end_overshoot_m, 0.05) << what;
      EXPECT_LE(fl.hold_z_pp_m, 0.04) << what;
      EXPECT_LE(fl.hold_yaw_pp_rad, 2.0 * 0.01745) << what;
      EXPECT_TRUE(fl.landing_error_m) << what;
    }
    EXPECT_EQ(f.flights.size(), f.landing_errors_m.size()) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryScenario, ::testing::ValuesIn(world::builtinScenarioNames()),
                         [](const auto& info) { return info.param; });

}  // namespace

namespace {

using morphnav::testing::maxTrajectoryZ;

// Ground-first on `world`: its one goal reached by a flight, without collisions.
stack::RunResult groundFirstFlight(stack::MissionWorld& world) {
  stack::RunOptions opt;
  opt.policy = mission::Policy::kGroundFirst;
  stack::RunResult r = stack::runSimMission(world, opt);
  EXPECT_EQ(r.outcome, "success");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.goals.size(), 1u);
  EXPECT_GT(r.goals.empty() ? 0.0 : r.goals[0].report.distance_air_m, 0.0);
  return r;
}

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
  const auto r = groundFirstFlight(world);  // it flies: no ramp down
  const double z_max = maxTrajectoryZ(r.trajectory_csv);
  EXPECT_GT(z_max, 1.6);
  EXPECT_LT(z_max, 2.1);  // 1.8 m above the floor (+ overshoot), not 3.0 m
}

}  // namespace

namespace {

// A goal inside a closed box with a roof (walls 1 m, roof 1.2 .. 1.3 m over the whole box).
stack::MissionWorld& roofedBoxWorld() {
  static stack::MissionWorld w([] {
    world::Scenario sc;
    sc.name = "roofed_box";
    sc.world = world::World({{-2.0, -3.0, 0.0}, {7.0, 3.0, 4.0}}, 0.0,
                            {world::Solid::box({3.0, 0.0, 0.5}, {0.1, 2.0, 1.0}),
                             world::Solid::box({5.0, 0.0, 0.5}, {0.1, 2.0, 1.0}),
                             world::Solid::box({4.0, -1.0, 0.5}, {2.1, 0.1, 1.0}),
                             world::Solid::box({4.0, 1.0, 0.5}, {2.1, 0.1, 1.0}),
                             world::Solid::box({4.0, 0.0, 1.25}, {2.2, 2.2, 0.1})});
    sc.robot = robot::builtinM4Profile();
    sc.start = core::Pose3::fromXyzYaw(0.0, 0.0, 0.0, 0.0);
    sc.goals = {{"inside_the_box", {4.0, 0.0, 0.0}}};
    return sc;
  }());
  return w;
}

TEST(StraightFlight, TheWholeFlightIsCheckedAndARoofOverTheGoalIsRefusedBeforeTakeOff) {
  // No ground path into the box and no way down through its roof: the paper's policy refuses
  // the flight before take-off, naming the blocked descent (it used to take off, press against
  // the roof and time out in the air). Energy-optimal finds no plan either.
  for (const auto policy : {mission::Policy::kGroundFirst, mission::Policy::kEnergyOptimal}) {
    stack::RunOptions opt;
    opt.policy = policy;
    const auto r = stack::runSimMission(roofedBoxWorld(), opt);
    EXPECT_NE(r.outcome, "success");
    EXPECT_EQ(r.collisions, 0);
    EXPECT_TRUE(r.sim_failures.empty());
    EXPECT_FALSE(r.final_armed);
    ASSERT_EQ(r.goals.size(), 1u);
    EXPECT_EQ(r.goals[0].report.distance_air_m, 0.0);
    EXPECT_LT(r.measuredTotal(), 500.0);
    if (policy == mission::Policy::kGroundFirst) {
      const bool named = std::any_of(r.transitions.begin(), r.transitions.end(), [](const auto& t) {
        return t.reason.find("descent of the straight flight meets a known obstacle") !=
               std::string::npos;
      });
      EXPECT_TRUE(named);
    }
  }
}

// The same box without the roof: the level leg is raised over the walls it knows only where
// they need it, and the flight goes in.
TEST(StraightFlight, WithoutTheRoofTheSameFlightGoesIn) {
  world::Scenario sc = roofedBoxWorld().scenario();
  auto solids = sc.world.solids();
  solids.pop_back();  // the roof
  sc.world = world::World(sc.world.bounds(), 0.0, solids);
  stack::MissionWorld open(sc);
  groundFirstFlight(open);
}

}  // namespace

namespace {

// The two flight followers side by side on the scenarios with flights, same simulator and plan:
// the figures #19 asks to be shown, not claimed.
TEST(FlightFollower, TheTrajectoryTracksAndLandsCloserThanTheCarrot) {
  std::printf("%-10s %-14s %-10s %8s %8s %8s %8s %8s %9s\n", "scenario", "policy", "follower",
              "rms m", "max m", "land m", "fly s", "energy J", "pred err%");
  for (const char* name : {"cast_arena", "platform"}) {
    stack::MissionWorld world(world::loadBuiltinScenario(name));
    for (auto policy : {mission::Policy::kGroundFirst, mission::Policy::kEnergyOptimal}) {
      std::map<mission::FlightFollower, stack::RunResult> runs;
      for (auto follower :
           {mission::FlightFollower::kCarrot, mission::FlightFollower::kTrajectory}) {
        stack::RunOptions opt;
        opt.policy = policy;
        opt.executive.flight_follower = follower;
        const auto r = stack::runSimMission(world, opt);
        ASSERT_EQ(r.outcome, "success") << name;
        double flying = 0.0;
        for (std::size_t i = 0; i + 1 < r.transitions.size(); ++i)
          if (r.transitions[i].to == mission::State::kFlying)
            flying += r.transitions[i + 1].time_s - r.transitions[i].time_s;
        std::printf("%-10s %-14s %-10s %8.3f %8.3f %8.3f %8.1f %8.0f %9.1f\n", name,
                    r.policy.c_str(), std::string(mission::flightFollowerName(follower)).c_str(),
                    r.flight.rms_path_deviation_m, r.flight.max_path_deviation_m,
                    r.flight.maxLandingError(), flying, r.measuredTotal(),
                    100.0 * (r.predictedTotal() - r.measuredTotal()) / r.measuredTotal());
        runs.emplace(follower, r);
      }
      const auto& carrot = runs.at(mission::FlightFollower::kCarrot).flight;
      const auto& traj = runs.at(mission::FlightFollower::kTrajectory).flight;
      EXPECT_LT(traj.rms_path_deviation_m, 0.6 * carrot.rms_path_deviation_m) << name;
      EXPECT_LT(traj.max_path_deviation_m, carrot.max_path_deviation_m) << name;
      EXPECT_LT(traj.takeoff_overshoot_m, carrot.takeoff_overshoot_m) << name;
      EXPECT_LE(traj.maxLandingError(), std::max(0.03, 0.6 * carrot.maxLandingError())) << name;
    }
  }
}

}  // namespace
