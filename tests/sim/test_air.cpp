#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control/flight_trajectory.hpp"
#include "sim_test_util.hpp"

using namespace morphnav;
using namespace morphnav::sim;
using sim::test_util::flatWorld;
using sim::test_util::morphToAir;

namespace {

struct Flight {
  Simulation sim;
  explicit Flight(SimParams p = {}, std::vector<world::Solid> solids = {},
                  core::Pose3 start = core::Pose3::fromXyzYaw(0, 0, 0, 0))
      : sim(flatWorld(std::move(solids)), robot::builtinM4Profile(), start, p) {}
  // Morph, arm, take off to `alt`, wait until the climb is done.
  bool airborne(double alt) {
    if (!morphToAir(sim) || !sim.vehicle().arm() || !sim.vehicle().takeoff(alt)) return false;
    return sim.runUntil([&] { return sim.vehicle().air().phase() == FlightPhase::kFlying; }, 20);
  }
};

}  // namespace

TEST(Air, ArmRefusedInUgvConfiguration) {
  Flight f;
  EXPECT_FALSE(f.sim.vehicle().arm());
  EXPECT_FALSE(f.sim.vehicle().takeoff(1.5));
}

TEST(Air, TakeoffWaitsForTheLatencyThenClimbs) {
  Flight f;
  ASSERT_TRUE(morphToAir(f.sim));
  ASSERT_TRUE(f.sim.vehicle().arm());
  ASSERT_TRUE(f.sim.vehicle().takeoff(1.5));
  const double latency = f.sim.params().air.command_latency_s;
  f.sim.runFor(latency - 0.05);
  EXPECT_DOUBLE_EQ(f.sim.vehicle().pose().position.z(), 0.0);  // no motion during the latency
  f.sim.runFor(2.0);
  EXPECT_GT(f.sim.vehicle().pose().position.z(), 0.2);
  EXPECT_TRUE(
      f.sim.runUntil([&] { return f.sim.vehicle().air().phase() == FlightPhase::kFlying; }, 20));
  EXPECT_FALSE(f.sim.failed());
}

TEST(Air, ReachesAndHoldsTargetWithVisibleOvershoot) {
  Flight f;
  ASSERT_TRUE(f.airborne(1.5));
  f.sim.runFor(10.0);
  const core::Vec3 target(4.0, 0.0, 2.5);
  f.sim.vehicle().setPositionTarget(target, 0.8);
  const auto start = f.sim.vehicle().pose().position;
  const double latency = f.sim.params().air.command_latency_s;
  // Latency: nothing moves (beyond hover jitter) until the command arrives.
  double max_move_early = 0.0;
  double overshoot_x = 0.0, overshoot_z = 0.0, overshoot_yaw = 0.0;
  const double t0 = f.sim.time();
  while (f.sim.time() < t0 + 25.0) {
    f.sim.step();
    const auto& p = f.sim.vehicle().pose().position;
    if (f.sim.time() < t0 + latency - 0.01)
      max_move_early = std::max(max_move_early, (p - start).norm());
    overshoot_x = std::max(overshoot_x, p.x() - target.x());
    overshoot_z = std::max(overshoot_z, p.z() - target.z());
    overshoot_yaw = std::max(overshoot_yaw, f.sim.vehicle().pose().yaw() - 0.8);
  }
  EXPECT_LT(max_move_early, 1e-3);
  const auto& p = f.sim.vehicle().pose().position;
  EXPECT_LT((p - target).norm(), 0.05) << p.transpose();  // holds the target in still air
  EXPECT_NEAR(f.sim.vehicle().pose().yaw(), 0.8, 0.02);
  // The delayed feedback makes the paper's overshoot visible (but bounded).
  std::printf("overshoot x %.3f m, z %.3f m, yaw %.3f rad\n", overshoot_x, overshoot_z,
              overshoot_yaw);
  EXPECT_GT(overshoot_z, 0.05);
  EXPECT_GT(overshoot_yaw, 0.03);
  EXPECT_LT(overshoot_x, 0.6);
  EXPECT_LT(overshoot_z, 0.5);
  EXPECT_FALSE(f.sim.failed());
}

// A 4 m step flown as a jerk-limited trajectory streamed at 10 Hz with velocity and acceleration
// feed-forward, compensated for the controller's delays (control::compensatedSetpoint, the
// executive's defaults), against the same step as one position target (the test above): the
// overshoot the paper saw is the position-only follower's.
struct StepResult {
  double overshoot_x = 0.0;                   ///< beyond the target
  double max_cross_m = 0.0;                   ///< off the line, y
  double arrival_s = 0.0;                     ///< within 5 cm of the target, from the first command
  double hold_z_pp = 0.0, hold_yaw_pp = 0.0;  ///< peak to peak over the last 5 s
  double final_err_m = 0.0;
};
StepResult flyStep(bool feed_forward) {
  Flight f;
  EXPECT_TRUE(f.airborne(1.5));
  f.sim.runFor(10.0);
  const core::Vec3 start = f.sim.vehicle().pose().position;
  const core::Vec3 target = start + core::Vec3(4.0, 0.0, 0.0);
  const control::TrajectoryLimits lim{1.0, 0.75, 0.5, 1.5, 1.5, 5.0};
  const control::FlightTrajectory traj({start, target}, lim);
  const auto& air = f.sim.params().air;
  const control::AutopilotDelays delays{air.feedback_delay_s, air.velocity_delay_s,
                                        air.attitude_time_constant_s};
  StepResult r;
  const double t0 = f.sim.time();
  double next_send = t0;
  double zmin = 1e9, zmax = -1e9, ymin = 1e9, ymax = -1e9;
  bool arrived = false;
  while (f.sim.time() < t0 + 20.0) {
    if (f.sim.time() >= next_send) {
      next_send += 0.1;
      if (feed_forward) {
        const auto sp = control::compensatedSetpoint(traj, f.sim.time() - t0, delays);
        f.sim.vehicle().setTrajectoryTarget(sp.position, sp.velocity, sp.acceleration);
      } else if (f.sim.time() == t0) {
        f.sim.vehicle().setPositionTarget(target);
      }
    }
    f.sim.step();
    const auto& p = f.sim.vehicle().pose().position;
    r.overshoot_x = std::max(r.overshoot_x, p.x() - target.x());
    r.max_cross_m = std::max(r.max_cross_m, std::abs(p.y() - start.y()));
    if (!arrived && (p - target).norm() < 0.05) arrived = true, r.arrival_s = f.sim.time() - t0;
    if (f.sim.time() > t0 + 15.0) {
      zmin = std::min(zmin, p.z()), zmax = std::max(zmax, p.z());
      const double yaw = f.sim.vehicle().pose().yaw();
      ymin = std::min(ymin, yaw), ymax = std::max(ymax, yaw);
    }
  }
  r.final_err_m = (f.sim.vehicle().pose().position - target).norm();
  r.hold_z_pp = zmax - zmin;
  r.hold_yaw_pp = ymax - ymin;
  EXPECT_FALSE(f.sim.failed());
  return r;
}

TEST(Air, TrajectorySetpointsWithFeedForwardStepWithoutOvershoot) {
  const StepResult pos = flyStep(false), traj = flyStep(true);
  std::printf("4 m step   overshoot  arrival (5 cm)  final error  hold z / yaw p-p (last 5 s)\n");
  for (const auto& [name, r] : {std::pair{"position", pos}, std::pair{"traj+ff", traj}})
    std::printf("%-9s  %.3f m    %.2f s          %.3f m      %.3f m / %.4f rad\n", name,
                r.overshoot_x, r.arrival_s, r.final_err_m, r.hold_z_pp, r.hold_yaw_pp);
  EXPECT_LE(traj.overshoot_x, 0.05);
  EXPECT_GT(pos.overshoot_x, 0.2);  // the follower it replaces, same simulator
  EXPECT_LT(traj.max_cross_m, 0.01);
  // Holding after settling: within +-2 cm and +-1 degree.
  EXPECT_LT(traj.hold_z_pp, 0.04);
  EXPECT_LT(traj.hold_yaw_pp, 2.0 * 0.01745);
  EXPECT_LT(traj.final_err_m, 0.05);
}

// Peak horizontal speed and climb rate on a long diagonal flight.
std::pair<double, double> peakSpeeds(SimParams p) {
  Flight f(p);
  EXPECT_TRUE(f.airborne(1.5));
  f.sim.vehicle().setPositionTarget({15.0, -10.0, 3.0}, std::nullopt);
  double vmax = 0.0, climb = 0.0;
  for (int i = 0; i < 4000; ++i) {
    f.sim.step();
    const auto& v = f.sim.vehicle().velocity();
    vmax = std::max(vmax, v.head<2>().norm());
    climb = std::max(climb, v.z());
  }
  return {vmax, climb};
}

TEST(Air, RespectsSpeedLimitsWithoutDelay) {
  SimParams p;
  p.air.feedback_delay_s = p.air.velocity_delay_s = 0.0;
  const auto [vmax, climb] = peakSpeeds(p);
  const auto lim = robot::builtinM4Profile().air;
  EXPECT_LT(vmax, lim.max_speed * 1.05);
  EXPECT_GT(vmax, lim.max_speed * 0.9);
  EXPECT_LT(climb, lim.climb_rate * 1.1);
}

TEST(Air, DelayedFeedbackOvershootsTheSpeedLimitBoundedly) {
  // The demand is limited; the late estimate lets the real speed run past it (paper: overshoot).
  const auto [vmax, climb] = peakSpeeds(SimParams{});
  const auto lim = robot::builtinM4Profile().air;
  EXPECT_GT(vmax, lim.max_speed * 1.02);
  EXPECT_LT(vmax, lim.max_speed * 1.3);
  EXPECT_LT(climb, lim.climb_rate * 1.5);
}

TEST(Air, LandsOnAPlatformTopAndDisarms) {
  world::Solid platform = world::Solid::box({3.0, 0.0, 0.4}, {2.0, 2.0, 0.8}, 0.0, true);
  Flight f({}, {platform});
  ASSERT_TRUE(f.airborne(1.5));
  f.sim.vehicle().setPositionTarget({3.0, 0.0, 1.8}, std::nullopt);
  f.sim.runFor(12.0);
  ASSERT_TRUE(f.sim.vehicle().land());
  ASSERT_TRUE(f.sim.runUntil([&] { return f.sim.vehicle().air().landed(); }, 30.0));
  const auto& p = f.sim.vehicle().pose().position;
  EXPECT_NEAR(p.z(), 0.8, 1e-9);  // on the platform top, not the ground
  EXPECT_LT(std::hypot(p.x() - 3.0, p.y()), 0.3);
  EXPECT_FALSE(f.sim.vehicle().air().armed());  // LAND disarms after touchdown
  bool landed_event = false;
  for (const auto& e : f.sim.eventLog())
    landed_event = landed_event || e.type == SimEventType::kLanded;
  EXPECT_TRUE(landed_event);
  EXPECT_FALSE(f.sim.failed());
}

TEST(Air, FlyingIntoAWallIsACollision) {
  world::Solid wall = world::Solid::box({3.0, 0.0, 1.5}, {0.2, 6.0, 3.0});
  Flight f({}, {wall});
  ASSERT_TRUE(f.airborne(1.5));
  f.sim.vehicle().setPositionTarget({6.0, 0.0, 1.5}, std::nullopt);
  f.sim.runFor(10.0);
  EXPECT_TRUE(f.sim.failed());
  EXPECT_GE(f.sim.collisionCount(), 1);
  EXPECT_LT(f.sim.vehicle().pose().position.x(), 3.0 - 0.1);  // stopped at the wall
}

TEST(Air, WindGustsPerturbButTheControllerHolds) {
  SimParams p;
  p.air.wind_enabled = true;
  p.air.wind_mean_mps = core::Vec3(1.0, 0.0, 0.0);
  p.air.gust_sigma_mps = 0.5;
  Flight f(p);
  ASSERT_TRUE(f.airborne(1.5));
  f.sim.vehicle().setPositionTarget({0.0, 0.0, 1.5}, std::nullopt);
  f.sim.runFor(20.0);
  const auto& pos = f.sim.vehicle().pose().position;
  EXPECT_LT((pos - core::Vec3(0, 0, 1.5)).norm(), 0.5);
  EXPECT_FALSE(f.sim.failed());
}

TEST(Air, ForcedDisarmInFlightFallsAndIsAHardLanding) {
  Flight f;
  ASSERT_TRUE(f.airborne(2.0));
  EXPECT_FALSE(f.sim.vehicle().disarm());  // refused in the air
  ASSERT_TRUE(f.sim.vehicle().disarm(true));
  EXPECT_FALSE(f.sim.vehicle().air().landed());
  EXPECT_TRUE(f.sim.runUntil([&] { return f.sim.vehicle().air().landed(); }, 5.0));
  EXPECT_DOUBLE_EQ(f.sim.vehicle().pose().position.z(), 0.0);
  EXPECT_TRUE(f.sim.failed());
  bool hard = false;
  for (const auto& e : f.sim.eventLog())
    hard = hard || e.type == SimEventType::kHardLanding;
  EXPECT_TRUE(hard);
}
