#include <gtest/gtest.h>

#include <cmath>

#include "core/units.hpp"
#include "sim/ground_vehicle.hpp"
#include "sim/rng.hpp"
#include "sim_test_util.hpp"

using namespace morphnav;
using namespace morphnav::sim;
using sim::test_util::flatWorld;
using sim::test_util::quietParams;

namespace {
const robot::RobotProfile kM4 = robot::builtinM4Profile();
constexpr double kDt = 0.005;

robot::WheelSpeeds wheelsFor(double v, double w) {
  return robot::unicycleToWheels(v, w, kM4.ground.track_width, 0.5 * kM4.wheel_diameter);
}
}  // namespace

TEST(Ground, NeverExceedsLimitsUnderRandomCommands) {
  GroundVehicle g(kM4, GroundSimParams{}, 42);
  Rng rng(99, 0);
  const auto& lim = kM4.ground;
  const double eps = 1e-12;
  Twist2 prev;
  for (int i = 0; i < 40000; ++i) {
    if (i % 37 == 0) {  // new random (often absurd) set-points every ~0.2 s
      robot::WheelSpeeds w;
      for (auto& x : w)
        x = (rng.uniform() - 0.5) * 60.0;
      if (i % 370 == 0) w[1] = std::nan("");  // garbage is treated as 0
      g.setWheelSpeeds(w);
    }
    g.step(kDt);
    const Twist2 t = g.wheelTwist();
    ASSERT_LE(t.linear, lim.max_speed + eps);
    ASSERT_GE(t.linear, -lim.max_reverse_speed - eps);
    ASSERT_LE(std::abs(t.angular), lim.max_yaw_rate + eps);
    ASSERT_LE(std::abs(t.linear - prev.linear), lim.max_accel * kDt + eps);
    ASSERT_LE(std::abs(t.angular - prev.angular), lim.max_yaw_accel * kDt + eps);
    // Slip only loses motion.
    ASSERT_LE(std::abs(g.bodyTwist().linear), std::abs(t.linear) + eps);
    ASSERT_LE(std::abs(g.bodyTwist().angular), std::abs(t.angular) + eps);
    ASSERT_TRUE(std::isfinite(t.linear) && std::isfinite(t.angular));
    prev = t;
  }
}

TEST(Ground, StraightDriveAndEncodersMatchKinematicsWithoutSlip) {
  GroundSimParams p;
  p.slip_sigma = p.yaw_slip_sigma = 0.0;
  GroundVehicle g(kM4, p, 1);
  g.setWheelSpeeds(wheelsFor(0.4, 0.0));
  double x = 0.0;
  for (int i = 0; i < 1000; ++i)  // 5 s
    x += g.step(kDt).linear * kDt;
  // Ramp at 0.5 m/s^2 to 0.4 m/s (0.8 s), then cruise; the speed is updated before the
  // position in each step, which adds half a step at the final speed.
  const double expected = 0.4 * 5.0 - 0.4 * 0.8 / 2.0 + 0.4 * kDt / 2.0;
  EXPECT_NEAR(x, expected, 1e-9);
  const double r = 0.5 * kM4.wheel_diameter;
  const auto counts = g.encoderCounts();
  for (auto c : counts)
    EXPECT_EQ(c, static_cast<std::int64_t>(
                     std::floor(x / r * p.encoder_counts_per_rev / (2.0 * core::kPi))));
  const auto speeds = g.wheelSpeeds();
  for (double w : speeds)
    EXPECT_NEAR(w, 0.4 / r, 1e-12);
}

TEST(Ground, TurnInPlaceCountsOppositeEncoders) {
  SimParams p = quietParams();
  Simulation sim(flatWorld(), kM4, core::Pose3::fromXyzYaw(0, 0, 0, 0), p);
  ASSERT_TRUE(sim.vehicle().setWheelSpeeds(wheelsFor(0.0, 0.5)));
  sim.runFor(2.0);
  const auto c = sim.vehicle().encoderCounts();
  EXPECT_LT(c[0], 0);
  EXPECT_GT(c[1], 0);
  EXPECT_EQ(c[0], c[2]);
  EXPECT_EQ(c[1], c[3]);
  // Ramp 0.25 s at 2 rad/s^2, then 0.5 rad/s (plus half a step, as above).
  EXPECT_NEAR(sim.vehicle().pose().yaw(), 1.0 - 0.0625 + 0.5 * kDt / 2, 1e-9);
  EXPECT_NEAR(sim.vehicle().pose().position.norm(), 0.0, 1e-12);
}

TEST(Ground, SlipLosesALittleDistance) {
  Simulation sim(flatWorld(), kM4, core::Pose3::fromXyzYaw(0, 0, 0, 0), SimParams{});
  sim.vehicle().setWheelSpeeds(wheelsFor(0.4, 0.0));
  sim.runFor(10.0);
  const double r = 0.5 * kM4.wheel_diameter;
  const double wheel_distance = sim.vehicle().ground().wheelAngles()[0] * r;
  const double x = sim.vehicle().pose().position.x();
  EXPECT_LT(x, wheel_distance);
  EXPECT_GT(x, 0.85 * wheel_distance);
}

TEST(Ground, DriveIntoAWallIsOneCollisionEventAndStopsTheRobot) {
  // Wall face at x = 2.0; the UGV's front is 0.35 m ahead of its origin.
  world::Solid wall = world::Solid::box({2.1, 0.0, 0.5}, {0.2, 4.0, 1.0});
  Simulation sim(flatWorld({wall}), kM4, core::Pose3::fromXyzYaw(0, 0, 0, 0), SimParams{});
  sim.vehicle().setWheelSpeeds(wheelsFor(0.4, 0.0));
  for (int i = 0; i < 3000; ++i) {  // 15 s, pushing the whole time
    sim.step();
    sim.vehicle().setWheelSpeeds(wheelsFor(0.4, 0.0));
  }
  EXPECT_TRUE(sim.failed());
  EXPECT_EQ(sim.collisionCount(), 1);
  int collisions = 0;
  for (const auto& e : sim.takeEvents())
    collisions += e.type == SimEventType::kCollision;
  EXPECT_EQ(collisions, 1);
  const double front = sim.vehicle().pose().position.x() + 0.35;
  EXPECT_LE(front, 2.0);
  EXPECT_GT(front, 2.0 - 0.01);
}

TEST(Ground, DrivingOffAPlatformIsAFall) {
  world::Solid platform = world::Solid::box({0.0, 0.0, 0.25}, {2.0, 2.0, 0.5}, 0.0, true);
  Simulation sim(flatWorld({platform}), kM4, core::Pose3::fromXyzYaw(0, 0, 0, 0), SimParams{});
  EXPECT_DOUBLE_EQ(sim.vehicle().pose().position.z(), 0.5);
  sim.vehicle().setWheelSpeeds(wheelsFor(0.4, 0.0));
  sim.runFor(5.0);
  EXPECT_TRUE(sim.failed());
  bool fall = false;
  for (const auto& e : sim.eventLog())
    fall = fall || e.type == SimEventType::kFall;
  EXPECT_TRUE(fall);
}

TEST(Ground, WheelCommandsIgnoredOutsideTheUgvConfiguration) {
  Simulation sim(flatWorld(), kM4, core::Pose3::fromXyzYaw(0, 0, 0, 0), SimParams{});
  ASSERT_TRUE(test_util::morphToAir(sim));
  EXPECT_FALSE(sim.vehicle().setWheelSpeeds(wheelsFor(0.4, 0.0)));
  sim.runFor(1.0);
  EXPECT_NEAR(sim.vehicle().pose().position.norm(), 0.0, 1e-12);
}
