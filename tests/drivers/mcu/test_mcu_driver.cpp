// Host driver <-> the real firmware (SimulatedMcu on a KinematicBase) over an in-memory link
// with a SimClock and 1 ms steps: fully deterministic. The same pairing over a real pty is in
// test_mcu_pty.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "drivers/mcu/mcu_base_controller.hpp"
#include "memory_link.hpp"
#include "sim/mcu/kinematic_base.hpp"
#include "sim/mcu/simulated_mcu.hpp"

using namespace morphnav;
using namespace morphnav::drivers::mcu;
using namespace morphnav::drivers::mcu::testing;
using robot::CommandState;
using robot::LocomotionMode;

namespace {

class Link : public ::testing::Test {
 protected:
  explicit Link(McuLinkConfig cfg = McuLinkConfig{})
      : driver(link.host, clock, cfg), mcu(base, clock, link.mcu) {}

  /// One millisecond of the robot: physics, MCU loop, host loop.
  void stepMs(int ms = 1, bool run_mcu = true) {
    for (int i = 0; i < ms; ++i) {
      clock.advanceNs(1'000'000);
      base.step(1e-3);
      if (run_mcu) mcu.update();
      driver.update();
    }
  }
  /// Drives with `speeds` re-sent every 20 ms (as the executive does) for `ms`.
  void drive(const robot::WheelSpeeds& speeds, int ms) {
    for (int t = 0; t < ms; t += 20) {
      driver.setWheelVelocities(speeds);
      stepMs(20);
    }
  }
  /// Counts frames of `type` waiting in a pipe (without consuming them).
  static int framesIn(const Pipe& p, MsgType type) {
    FrameDecoder d;
    int n = 0;
    for (auto b : p.bytes)
      n += d.push(b) == FrameDecoder::Result::kPacket && d.packet().type == type;
    return n;
  }

  core::SimClock clock;
  MemoryLink link;
  sim::mcu::KinematicBase base;
  McuBaseController driver;
  sim::mcu::SimulatedMcu mcu;
};

constexpr double kR = 0.125;  // default wheel radius
constexpr double kCount = 2.0 * std::numbers::pi / 4096.0;

}  // namespace

TEST_F(Link, ConnectsAndReportsStatus) {
  EXPECT_FALSE(driver.status().connected);
  EXPECT_TRUE(driver.status().fault_bits & kFaultLinkLost);
  stepMs(100);
  const auto& s = driver.status();
  EXPECT_TRUE(s.connected);
  EXPECT_DOUBLE_EQ(s.battery_voltage, 22.2);
  EXPECT_DOUBLE_EQ(s.battery_current, 0.5);
  EXPECT_EQ(s.configuration, LocomotionMode::kGround);
  EXPECT_FALSE(s.morphing);
  EXPECT_DOUBLE_EQ(s.last_status_s, 0.100);  // statuses at t = 1, 20, 40, ..., 100 ms
  EXPECT_EQ(driver.stats().decoder.rejected(), 0u);
  EXPECT_EQ(driver.stats().sequence_gaps, 0u);
  EXPECT_EQ(driver.stats().status_rx, 6u);
}

TEST_F(Link, OdometryDrivingStraight) {
  drive({4.0, 4.0, 4.0, 4.0}, 1000);
  // Speeds come from 20 ms encoder deltas: resolution one count per status period.
  EXPECT_NEAR(driver.status().odometry.linear, 4.0 * kR, kCount / 0.02 * kR);
  EXPECT_NEAR(driver.status().wheel_speeds[3], 4.0, kCount / 0.02);
  stepMs(400);  // commands stop: watchdog at 200 ms, wheels spin down, statuses catch up
  const auto& o = driver.status().odometry;
  const double truth = base.encoderCounts()[0] * kCount * kR;
  // Last command at 981 ms + 200 ms watchdog; the two 0.1 s ramps cancel out.
  EXPECT_NEAR(truth, 4.0 * kR * 1.18, 0.002);
  EXPECT_NEAR(o.pose.x, truth, 1e-12);
  EXPECT_NEAR(o.pose.y, 0.0, 1e-12);
  EXPECT_NEAR(o.pose.yaw, 0.0, 1e-12);
  EXPECT_EQ(o.linear, 0.0);
}

TEST_F(Link, OdometryTurningInPlace) {
  drive({-2.0, 2.0, -2.0, 2.0}, 500);
  stepMs(400);
  const double right = base.encoderCounts()[1] * kCount * kR;
  const double left = base.encoderCounts()[0] * kCount * kR;
  const auto& o = driver.status().odometry;
  EXPECT_NEAR(o.pose.yaw, (right - left) / 0.30, 1e-12);
  EXPECT_GT(o.pose.yaw, 0.5);  // counter-clockwise: right wheels forward
  // Encoders floor negative angles: left and right may differ by one count in magnitude.
  EXPECT_NEAR(o.pose.x, 0.0, kCount * kR);
  EXPECT_NEAR(o.pose.y, 0.0, kCount * kR);
}

TEST_F(Link, WatchdogStopsWheelsAfter200msJointsHold) {
  robot::JointAngles q{};
  q[1] = 0.3;
  q[5] = -0.2;
  driver.setJointTargets(q);
  driver.setWheelVelocities({3.0, 3.0, 3.0, 3.0});
  stepMs(1);  // the MCU applies the command at t = 1 ms
  EXPECT_DOUBLE_EQ(base.wheelCommand()[0], 3.0);
  stepMs(199);  // t = 200 ms: 199 ms after the command
  EXPECT_DOUBLE_EQ(base.wheelCommand()[0], 3.0);
  stepMs(1);  // t = 201 ms: 200 ms after the command
  EXPECT_EQ(base.wheelCommand(), (robot::WheelSpeeds{}));
  stepMs(500);
  EXPECT_EQ(base.wheelSpeeds(), (robot::WheelSpeeds{}));
  EXPECT_DOUBLE_EQ(base.jointTargets()[1], 0.3);
  EXPECT_NEAR(driver.status().joints[1], 0.3, 1e-4);
  EXPECT_NEAR(driver.status().joints[5], -0.2, 1e-4);
  EXPECT_TRUE(driver.status().fault_bits & fault::kWheelWatchdog);
}

TEST_F(Link, MorphAcknowledgedThenCompleted) {
  stepMs(50);
  const auto t = driver.morphTo(LocomotionMode::kAir);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kPending);
  stepMs(100);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kPending);  // acked, still moving
  EXPECT_TRUE(driver.status().morphing);
  const auto second = driver.morphTo(LocomotionMode::kGround);
  EXPECT_EQ(driver.commandStatus(second).state, CommandState::kRejected);
  stepMs(1100);  // pi/2 at 1.5 rad/s = 1.047 s
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kAccepted)
      << driver.commandStatus(t).detail;
  stepMs(40);
  EXPECT_EQ(driver.status().configuration, LocomotionMode::kAir);
  EXPECT_FALSE(driver.status().morphing);
  EXPECT_NEAR(driver.status().joints[0], std::numbers::pi / 2, 2e-4);
  EXPECT_NEAR(driver.status().joints[2], -std::numbers::pi / 2, 2e-4);
  EXPECT_EQ(framesIn(link.to_mcu, MsgType::kMorphCommand), 0);
  EXPECT_EQ(driver.commandStatus(9999).state, CommandState::kUnknown);
}

TEST_F(Link, MorphAckTimesOutAfterRetries) {
  const auto t = driver.morphTo(LocomotionMode::kAir);
  stepMs(999, /*run_mcu=*/false);  // MCU dead: nothing is read
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kPending);
  EXPECT_EQ(framesIn(link.to_mcu, MsgType::kMorphCommand), 4);  // first + 3 retries
  stepMs(1, false);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kTimedOut);
  EXPECT_NE(driver.commandStatus(t).detail.find("4 attempts"), std::string::npos);
}

TEST_F(Link, LostAckIsRecoveredByRetransmission) {
  stepMs(20);
  const auto t = driver.morphTo(LocomotionMode::kAir);
  clock.advanceNs(1'000'000);
  mcu.update();  // MCU acks ...
  ASSERT_EQ(framesIn(link.to_host, MsgType::kMorphAck), 1);
  link.to_host.bytes.clear();  // ... and the ack (plus a status) is lost on the line
  stepMs(300);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kPending);
  stepMs(1000);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kAccepted);
  EXPECT_GE(driver.stats().sequence_gaps, 1u);
}

TEST_F(Link, MorphFailureOnTheMcuIsARejection) {
  base.jamJoint(4);
  const auto t = driver.morphTo(LocomotionMode::kAir);
  stepMs(9990);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kPending);
  stepMs(20);  // the MCU gives up at 10 s
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kRejected);
  stepMs(20);
  EXPECT_TRUE(driver.status().fault_bits & fault::kMorphFailed);
  EXPECT_TRUE(driver.status().fault_bits & kFaultConfigurationUnknown);
}

class ShortMorphTimeout : public Link {
 protected:
  static McuLinkConfig cfg() {
    McuLinkConfig c;
    c.morph_timeout_s = 2.0;
    return c;
  }
  ShortMorphTimeout() : Link(cfg()) {}
};

TEST_F(ShortMorphTimeout, NoCompletionReportTimesOut) {
  base.jamJoint(4);
  const auto t = driver.morphTo(LocomotionMode::kAir);
  stepMs(1);  // acked at t = 1 ms
  stepMs(1999);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kPending);
  stepMs(1);
  EXPECT_EQ(driver.commandStatus(t).state, CommandState::kTimedOut);
  EXPECT_NE(driver.commandStatus(t).detail.find("completion"), std::string::npos);
}

TEST_F(Link, LinkLossDetectedAndRecovered) {
  stepMs(100);
  ASSERT_TRUE(driver.status().connected);
  stepMs(499, false);  // last status read at t = 100 ms; the link timeout is 500 ms
  EXPECT_TRUE(driver.status().connected);
  stepMs(500, false);
  EXPECT_FALSE(driver.status().connected);
  EXPECT_TRUE(driver.status().fault_bits & kFaultLinkLost);
  EXPECT_EQ(driver.stats().link_losses, 1u);
  link.to_mcu.bytes.clear();
  stepMs(25);
  EXPECT_TRUE(driver.status().connected);
  EXPECT_FALSE(driver.status().fault_bits & kFaultLinkLost);
}

TEST_F(Link, CorruptionAndDropsAreCountedAndTheStreamResyncs) {
  stepMs(21);  // two statuses so far
  const auto ok_before = driver.stats().decoder.frames_ok;
  // Corrupt the next status in flight, drop the one after: CRC error, then a sequence gap.
  clock.advanceNs(20'000'000);
  mcu.update();
  ASSERT_FALSE(link.to_host.bytes.empty());
  link.to_host.bytes[10] ^= 0x40;
  driver.update();
  EXPECT_EQ(driver.stats().decoder.rejected(), 1u);  // CRC or COBS, depending on the byte
  clock.advanceNs(20'000'000);
  mcu.update();
  link.to_host.bytes.clear();
  stepMs(40);
  const auto& st = driver.stats();
  EXPECT_EQ(st.decoder.resyncs, 1u);
  EXPECT_EQ(st.sequence_gaps, 1u);
  EXPECT_EQ(st.frames_lost, 2u);  // the corrupted one and the dropped one
  EXPECT_GT(st.decoder.frames_ok, ok_before);
  EXPECT_TRUE(driver.status().connected);
  // Garbage towards the MCU: rejected there, reported back in its status.
  const std::uint8_t junk[] = {0x07, 0x01, 0x01, 0x00};
  link.to_mcu.bytes.insert(link.to_mcu.bytes.end(), junk, junk + sizeof junk);
  stepMs(40);
  EXPECT_EQ(driver.stats().mcu_rx_errors, 1u);
}

TEST_F(Link, NonFiniteSetPointsBecomeZero) {
  driver.setWheelVelocities({NAN, INFINITY, -INFINITY, 1.0});
  stepMs(1);
  EXPECT_EQ(base.wheelCommand()[0], 0.0);
  EXPECT_EQ(base.wheelCommand()[1], 30.0);  // saturated at the firmware's limit
  EXPECT_EQ(base.wheelCommand()[2], -30.0);
  EXPECT_EQ(base.wheelCommand()[3], 1.0);
}

TEST(McuLinkConfig, ValidatesAndReadsTheProfile) {
  auto c = McuLinkConfig::fromProfile(robot::builtinM4Profile());
  EXPECT_DOUBLE_EQ(c.wheel_radius, 0.125);
  EXPECT_DOUBLE_EQ(c.track_width, robot::builtinM4Profile().ground.track_width);
  EXPECT_NO_THROW(c.validate());
  c.track_width = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}
