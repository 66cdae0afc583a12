// The firmware core against a fake hardware layer with exact millisecond time: watchdog,
// joints holding, morph sequencing (ack, completion, retransmission, refusal, timeout), status
// rate and contents.

#include <gtest/gtest.h>

#include "drivers/mcu/firmware/mcu_core.hpp"
#include "fake_hardware.hpp"

using namespace morphnav::drivers::mcu;
using namespace morphnav::drivers::mcu::testing;

namespace {

class Firmware : public ::testing::Test {
 protected:
  Firmware() : core(hw) { core.begin(); }

  template <class Msg>
  void deliver(const Msg& m) {
    const auto f = frameOf(m, seq++);
    core.receive(f.data(), f.size());
  }
  /// Advances time 1 ms at a time, ticking the firmware like the Due's loop.
  void runMs(std::uint32_t ms) {
    for (std::uint32_t i = 0; i < ms; ++i) {
      ++hw.now_ms;
      core.tick();
    }
  }
  std::vector<Received> sentOfType(MsgType t) {
    std::vector<Received> out;
    for (auto& r : hw.takeSent())
      if (r.type == t) out.push_back(r);
    return out;
  }

  FakeHardware hw;
  McuCore core;
  std::uint8_t seq = 0;
};

const WheelSpeedsMsg kDrive{{1000, 1200, 1000, 1200}};

}  // namespace

TEST_F(Firmware, BootsWithWheelsStoppedAndJointsHeld) {
  EXPECT_TRUE(core.wheelsStopped());
  EXPECT_EQ(hw.wheel, (std::array<std::int16_t, kWheels>{}));
  EXPECT_EQ(core.configuration(), Configuration::kUgv);  // all joints at 0 = the UGV pose
  EXPECT_EQ(hw.joint_writes, kJoints);                   // targets = current angles
  EXPECT_TRUE(core.faults() & fault::kWheelWatchdog);
}

TEST_F(Firmware, WatchdogStopsWheelsAfter200msAndJointsHold) {
  deliver(JointTargetsMsg{{100, 200, 300, 400, 500, 600, 700, 800}});
  hw.settleJoints();
  const auto joints_before = hw.target;
  const int joint_writes_before = hw.joint_writes;
  deliver(kDrive);  // at t = 0
  EXPECT_EQ(hw.wheel[1], 1200);
  EXPECT_FALSE(core.wheelsStopped());
  runMs(199);
  EXPECT_EQ(hw.wheel[1], 1200) << "still inside the 200 ms window";
  EXPECT_FALSE(core.faults() & fault::kWheelWatchdog);
  runMs(1);  // t = 200 ms: the command has expired
  EXPECT_TRUE(core.wheelsStopped());
  EXPECT_EQ(hw.wheel, (std::array<std::int16_t, kWheels>{}));
  EXPECT_TRUE(core.faults() & fault::kWheelWatchdog);
  EXPECT_EQ(hw.target, joints_before) << "joints hold their last target";
  EXPECT_EQ(hw.joint_writes, joint_writes_before) << "the watchdog never touches the joints";
  // A new command restarts the wheels and clears the fault.
  deliver(kDrive);
  EXPECT_EQ(hw.wheel[0], 1000);
  EXPECT_FALSE(core.faults() & fault::kWheelWatchdog);
}

TEST_F(Firmware, CommandsEvery100msKeepTheWheelsTurning) {
  for (int i = 0; i < 20; ++i) {
    deliver(kDrive);
    runMs(100);
    ASSERT_FALSE(core.wheelsStopped()) << i;
  }
}

TEST_F(Firmware, OtherFramesDoNotFeedTheWatchdog) {
  deliver(kDrive);
  for (int i = 0; i < 4; ++i) {
    runMs(50);
    deliver(HeartbeatMsg{hw.now_ms});
    deliver(JointTargetsMsg{});
  }
  EXPECT_TRUE(core.wheelsStopped());
}

TEST_F(Firmware, WheelCommandsAreClamped) {
  deliver(WheelSpeedsMsg{{32767, -32768, 5, -5}});
  EXPECT_EQ(hw.wheel[0], 30000);
  EXPECT_EQ(hw.wheel[1], -30000);
  EXPECT_EQ(hw.wheel[2], 5);
}

TEST_F(Firmware, JointTargetsClampedAndFlagged) {
  deliver(JointTargetsMsg{{32000, -32000, 0, 0, 0, 0, 0, 0}});
  EXPECT_EQ(hw.target[0], 31416);
  EXPECT_EQ(hw.target[1], -31416);
  EXPECT_TRUE(core.faults() & fault::kJointClamped);
}

TEST_F(Firmware, MorphAckThenCompletion) {
  deliver(kDrive);
  hw.takeSent();
  deliver(MorphCommandMsg{1, Configuration::kUas});
  auto acks = sentOfType(MsgType::kMorphAck);
  ASSERT_EQ(acks.size(), 1u);
  MorphAckMsg ack{};
  ASSERT_TRUE(decode(acks[0].payload.data(), acks[0].payload.size(), ack));
  EXPECT_EQ(ack.command_id, 1);
  EXPECT_EQ(ack.result, MorphResult::kAccepted);
  EXPECT_EQ(core.morphState(), MorphState::kMorphing);
  EXPECT_TRUE(core.wheelsStopped()) << "wheels stop for a morph";
  EXPECT_EQ(hw.target[0], 15708);
  EXPECT_EQ(hw.target[2], -15708);
  // Wheel and joint commands during the morph are not applied.
  deliver(kDrive);
  deliver(JointTargetsMsg{});
  EXPECT_EQ(hw.wheel[0], 0);
  EXPECT_EQ(hw.target[0], 15708);
  runMs(10);
  EXPECT_TRUE(sentOfType(MsgType::kMorphDone).empty());
  hw.settleJoints();
  runMs(1);
  auto done = sentOfType(MsgType::kMorphDone);
  ASSERT_EQ(done.size(), 1u);
  MorphDoneMsg d{};
  ASSERT_TRUE(decode(done[0].payload.data(), done[0].payload.size(), d));
  EXPECT_EQ(d.command_id, 1);
  EXPECT_EQ(d.result, MorphResult::kAccepted);
  EXPECT_EQ(d.configuration, Configuration::kUas);
  EXPECT_EQ(core.configuration(), Configuration::kUas);
  EXPECT_EQ(core.morphState(), MorphState::kIdle);
}

TEST_F(Firmware, MorphRetransmissionsAreIdempotent) {
  deliver(MorphCommandMsg{4, Configuration::kUas});
  deliver(MorphCommandMsg{4, Configuration::kUas});  // ack lost, host retries
  auto acks = sentOfType(MsgType::kMorphAck);
  ASSERT_EQ(acks.size(), 2u);
  EXPECT_EQ(acks[1].payload[1], static_cast<std::uint8_t>(MorphResult::kAccepted));
  // A different command while morphing is refused.
  deliver(MorphCommandMsg{5, Configuration::kUgv});
  acks = sentOfType(MsgType::kMorphAck);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].payload[0], 5);
  EXPECT_EQ(acks[0].payload[1], static_cast<std::uint8_t>(MorphResult::kBusy));
  hw.settleJoints();
  runMs(1);
  ASSERT_EQ(sentOfType(MsgType::kMorphDone).size(), 1u);
  // Retry after completion: both reports are repeated, nothing moves.
  const int writes = hw.joint_writes;
  deliver(MorphCommandMsg{4, Configuration::kUas});
  const auto sent = hw.takeSent();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].type, MsgType::kMorphAck);
  EXPECT_EQ(sent[1].type, MsgType::kMorphDone);
  EXPECT_EQ(hw.joint_writes, writes);
}

TEST_F(Firmware, MorphToCurrentConfigurationCompletesAtOnce) {
  deliver(MorphCommandMsg{9, Configuration::kUgv});
  const auto sent = hw.takeSent();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].type, MsgType::kMorphAck);
  EXPECT_EQ(sent[1].type, MsgType::kMorphDone);
  EXPECT_EQ(core.morphState(), MorphState::kIdle);
}

TEST_F(Firmware, UnsupportedTargetsAreRefused) {
  deliver(MorphCommandMsg{1, Configuration::kMip});
  deliver(MorphCommandMsg{2, static_cast<Configuration>(7)});
  const auto acks = sentOfType(MsgType::kMorphAck);
  ASSERT_EQ(acks.size(), 2u);
  for (const auto& a : acks)
    EXPECT_EQ(a.payload[1], static_cast<std::uint8_t>(MorphResult::kInvalidTarget));
  EXPECT_EQ(core.morphState(), MorphState::kIdle);
}

TEST_F(Firmware, MorphTimesOutWhenAJointJams) {
  deliver(MorphCommandMsg{3, Configuration::kUas});
  hw.settleJoints();
  hw.angle[6] = -1000;  // joint 6 stuck short of its pose
  hw.takeSent();
  runMs(9999);
  EXPECT_TRUE(sentOfType(MsgType::kMorphDone).empty());
  runMs(1);  // 10 s
  const auto done = sentOfType(MsgType::kMorphDone);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].payload[1], static_cast<std::uint8_t>(MorphResult::kFault));
  EXPECT_EQ(core.configuration(), Configuration::kUnknown);
  EXPECT_EQ(core.morphState(), MorphState::kFailed);
  EXPECT_TRUE(core.faults() & fault::kMorphFailed);
  EXPECT_EQ(hw.target[0], 15708) << "joints hold where the morph left them";
}

TEST_F(Firmware, StatusAt50HzWithMeasuredValues) {
  hw.encoder = {10, -20, 30, -40};
  hw.hw_faults = 0x05;
  hw.takeSent();
  core.tick();  // t = 0: the first status goes out at once
  runMs(1000);
  const auto st = sentOfType(MsgType::kStatus);
  ASSERT_EQ(st.size(), 51u);  // t = 0, 20, ..., 1000
  StatusMsg s{};
  ASSERT_TRUE(decode(st.back().payload.data(), st.back().payload.size(), s));
  EXPECT_EQ(s.time_ms, 1000u);
  EXPECT_EQ(s.encoder[1], -20);
  EXPECT_EQ(s.battery_mv, 22200);
  EXPECT_EQ(s.battery_current, 120);
  EXPECT_EQ(s.configuration, Configuration::kUgv);
  EXPECT_EQ(s.faults & 0xFF00u, 0x0500u);
  EXPECT_TRUE(s.faults & fault::kHostSilent) << "no host frame yet";
  EXPECT_TRUE(s.faults & fault::kWheelWatchdog);
}

TEST_F(Firmware, HeartbeatEverySecondAndSequenceNumbersCount) {
  hw.takeSent();
  runMs(3000);
  const auto all = hw.takeSent();
  int heartbeats = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    heartbeats += all[i].type == MsgType::kHeartbeat;
    if (i > 0) {
      EXPECT_EQ(static_cast<std::uint8_t>(all[i - 1].seq + 1), all[i].seq);
    }
  }
  EXPECT_EQ(heartbeats, 3);
}

TEST_F(Firmware, RejectsGarbageAndCountsHostSequenceGaps) {
  const std::uint8_t junk[] = {0x13, 0x37, 0x00, 0xFF, 0x01, 0x00};
  core.receive(junk, sizeof junk);
  EXPECT_EQ(core.rxRejected(), 2u);
  seq = 10;
  deliver(HeartbeatMsg{0});
  seq = 13;
  deliver(HeartbeatMsg{0});
  EXPECT_EQ(core.rxSequenceGaps(), 1u);
  EXPECT_EQ(core.rxStats().resyncs, 1u);
  // An unknown type or a short payload is counted, not acted on.
  const std::uint8_t one = 1;
  std::vector<std::uint8_t> f(kMaxFrame);
  f.resize(encodeFrame(static_cast<MsgType>(0x42), 14, &one, 1, f.data(), f.size()));
  core.receive(f.data(), f.size());
  f.resize(kMaxFrame);
  f.resize(encodeFrame(MsgType::kWheelSpeeds, 15, &one, 1, f.data(), f.size()));
  core.receive(f.data(), f.size());
  EXPECT_EQ(core.rxRejected(), 4u);
  EXPECT_TRUE(core.wheelsStopped());
}

// With a morph time configured (the robot's, McuConfig::morph_time_ms), the sequencer ramps the
// joint targets linearly from where the joints are to the pose: exact integer interpolation,
// the pose at the end, and done only once the joints are there.
TEST(FirmwareMorphRamp, TargetsMoveLinearlyOverTheMorphTime) {
  FakeHardware hw;
  McuConfig cfg;
  cfg.morph_time_ms[static_cast<int>(Configuration::kUas)] = 3000;
  McuCore core(hw, cfg);
  core.begin();
  std::uint8_t seq = 0;
  const auto f = frameOf(MorphCommandMsg{1, Configuration::kUas}, seq++);
  core.receive(f.data(), f.size());
  EXPECT_EQ(core.morphState(), MorphState::kMorphing);
  EXPECT_EQ(hw.target[0], 0);  // t = 0: where the joints are
  const auto at = [&](std::uint32_t ms) {
    while (hw.now_ms < ms) {
      ++hw.now_ms;
      hw.settleJoints();  // ideal servos: the joints follow the ramp
      core.tick();
    }
  };
  at(1000);
  EXPECT_EQ(hw.target[0], 15708 / 3);   // 5236: a third of pi/2 after a third of the time
  EXPECT_EQ(hw.target[2], -15708 / 3);  // right legs the other way
  EXPECT_EQ(hw.target[1], 0);           // swing joints stay
  at(1500);
  EXPECT_EQ(hw.target[0], 7854);
  EXPECT_EQ(core.morphState(), MorphState::kMorphing);
  at(2990);
  // Within the 0.02 rad tolerance of the pose since 2962 ms, but the ramp has not ended.
  EXPECT_GT(hw.target[0], 15708 - 200);
  EXPECT_EQ(core.morphState(), MorphState::kMorphing);
  at(3001);
  EXPECT_EQ(hw.target[0], 15708);
  EXPECT_EQ(core.morphState(), MorphState::kIdle);
  EXPECT_EQ(core.configuration(), Configuration::kUas);
}
