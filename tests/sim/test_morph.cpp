#include <gtest/gtest.h>

#include <cmath>

#include "sim/joints.hpp"
#include "sim_test_util.hpp"

using namespace morphnav;
using namespace morphnav::sim;
using robot::LocomotionMode;
using sim::test_util::flatWorld;

namespace {
const robot::RobotProfile kM4 = robot::builtinM4Profile();

Simulation restingSim() {
  return Simulation(flatWorld(), kM4, core::Pose3::fromXyzYaw(0, 0, 0, 0), SimParams{});
}
}  // namespace

TEST(Morph, TakesTheProfileTimeAndChangesTheFootprint) {
  Simulation sim = restingSim();
  auto& v = sim.vehicle();
  EXPECT_DOUBLE_EQ(v.box().width, kM4.ugv.width);
  ASSERT_EQ(v.requestMorph(LocomotionMode::kAir), MorphResult::kStarted);
  sim.runFor(0.5 * kM4.power_inputs.morph_time_to_uas_s);
  EXPECT_TRUE(v.morphState().morphing);
  EXPECT_FALSE(v.morphState().configuration.has_value());
  EXPECT_NEAR(v.morphState().progress, 0.5, 1e-9);
  EXPECT_GT(v.box().width, kM4.ugv.width);
  EXPECT_LT(v.box().width, kM4.uas.width);
  EXPECT_EQ(v.bucket(), EnergyBucket::kTransition);
  sim.runFor(0.5 * kM4.power_inputs.morph_time_to_uas_s);
  EXPECT_FALSE(v.morphState().morphing);
  ASSERT_TRUE(v.morphState().configuration.has_value());
  EXPECT_EQ(*v.morphState().configuration, LocomotionMode::kAir);
  EXPECT_DOUBLE_EQ(v.box().width, kM4.uas.width);
  EXPECT_DOUBLE_EQ(v.box().height, kM4.uas.height);
  const auto q = jointConfiguration(LocomotionMode::kAir);
  for (int i = 0; i < robot::kJointCount; ++i)
    EXPECT_NEAR(v.jointAngles()[i], q[i], 1e-9);
  EXPECT_EQ(v.requestMorph(LocomotionMode::kAir), MorphResult::kAlreadyThere);
  // And back.
  ASSERT_EQ(v.requestMorph(LocomotionMode::kGround), MorphResult::kStarted);
  sim.runFor(kM4.power_inputs.morph_time_to_ugv_s);
  EXPECT_EQ(v.morphState().configuration, LocomotionMode::kGround);
  EXPECT_DOUBLE_EQ(v.box().width, kM4.ugv.width);
}

TEST(Morph, RefusedWhileMoving) {
  Simulation sim = restingSim();
  sim.vehicle().setWheelSpeeds(robot::unicycleToWheels(0.3, 0.0, 0.30, 0.125));
  sim.runFor(1.0);
  EXPECT_EQ(sim.vehicle().requestMorph(LocomotionMode::kAir), MorphResult::kRefusedMoving);
  sim.runFor(0.01);
  auto events = sim.takeEvents();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().type, SimEventType::kMorphRefused);
  // Stopped: allowed.
  sim.vehicle().setWheelSpeeds({});
  sim.runFor(1.0);
  EXPECT_EQ(sim.vehicle().requestMorph(LocomotionMode::kAir), MorphResult::kStarted);
  EXPECT_EQ(sim.vehicle().requestMorph(LocomotionMode::kGround), MorphResult::kRefusedBusy);
}

TEST(Morph, RefusedWhenAirborneOrArmed) {
  Simulation sim = restingSim();
  auto& v = sim.vehicle();
  ASSERT_TRUE(test_util::morphToAir(sim));
  ASSERT_TRUE(v.arm());
  EXPECT_EQ(v.requestMorph(LocomotionMode::kGround), MorphResult::kRefusedArmed);
  ASSERT_TRUE(v.takeoff(1.5));
  sim.runFor(4.0);
  ASSERT_FALSE(v.air().landed());
  EXPECT_EQ(v.requestMorph(LocomotionMode::kGround), MorphResult::kRefusedAirborne);
  EXPECT_FALSE(v.setJointTarget(0, 0.0));  // joints locked in flight
  EXPECT_EQ(v.morphState().configuration, LocomotionMode::kAir);
  EXPECT_FALSE(sim.failed());
}

TEST(Morph, IndividualJointTargetsFollowTheServoRateLimit) {
  Simulation sim = restingSim();
  auto& v = sim.vehicle();
  const double rate = sim.params().joints.servo_rate_limit_rps;
  ASSERT_TRUE(v.setJointTarget(1, 1.0));
  EXPECT_FALSE(v.setJointTarget(8, 1.0));
  EXPECT_FALSE(v.setJointTarget(-1, 1.0));
  EXPECT_FALSE(v.setJointTarget(2, std::nan("")));
  sim.runFor(0.2);
  EXPECT_NEAR(v.jointAngles()[1], rate * 0.2, 1e-9);
  EXPECT_FALSE(v.morphState().configuration.has_value());  // between configurations
  EXPECT_FALSE(v.setWheelSpeeds({1, 1, 1, 1}));            // cannot drive like this
  sim.runFor(2.0);
  EXPECT_NEAR(v.jointAngles()[1], 1.0, 1e-12);
  // Driving the joints to the UAS angles one by one also reaches the UAS configuration.
  const auto q = jointConfiguration(LocomotionMode::kAir);
  ASSERT_TRUE(v.setJointTargets(q));
  sim.runFor(2.0);
  EXPECT_EQ(v.morphState().configuration, LocomotionMode::kAir);
  EXPECT_TRUE(v.arm());
  // A timed morph locks individual targets.
  v.disarm();
  ASSERT_EQ(v.requestMorph(LocomotionMode::kGround), MorphResult::kStarted);
  EXPECT_FALSE(v.setJointTarget(0, 0.3));
}

TEST(Morph, MipIsNotSupported) {
  Simulation sim = restingSim();
  EXPECT_EQ(sim.vehicle().requestMorph(LocomotionMode::kMip), MorphResult::kRefusedUnsupported);
}
