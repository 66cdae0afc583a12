// The vision pose to the autopilot: the client's VISION_POSITION_ESTIMATE bytes on a real UDP
// socket (golden bytes with an independent CRC), and the simulated ArduCopter fusing it as
// ArduPilot does with EK3_SRC1_POSXY/POSZ/YAW = 6 (client + FC over loopback UDP).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/clock.hpp"
#include "drivers/mavlink/ardupilot_client.hpp"
#include "drivers/mavlink/enums.hpp"
#include "drivers/mavlink/parser.hpp"
#include "drivers/transport/udp_socket.hpp"
#include "robot/robot_profile.hpp"
#include "sim/fc/sim_arducopter.hpp"
#include "sim/fc/vehicle_airframe.hpp"
#include "sim/vehicle.hpp"

using namespace morphnav;
using drivers::UdpSocket;
using drivers::mavlink::ArdupilotClient;
using robot::LandedState;

namespace {

// CRC-16/MCRF4XX written out here, independent of drivers/mavlink/crc.hpp.
std::uint16_t x25(const std::vector<std::uint8_t>& bytes) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : bytes) {
    std::uint8_t t = b ^ static_cast<std::uint8_t>(crc & 0xFF);
    t ^= static_cast<std::uint8_t>(t << 4);
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
  }
  return crc;
}

template <class T>
void putLe(std::vector<std::uint8_t>& out, T v) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // x86/ARM little-endian, as the wire
  out.insert(out.end(), b, b + sizeof(T));
}

/// A link that takes nothing (full buffer / no peer).
class RefusingStream final : public drivers::ByteStream {
 public:
  std::size_t read(std::span<std::uint8_t>) override { return 0; }
  std::size_t write(std::span<const std::uint8_t>) override { return 0; }
  std::string describe() const override { return "refusing"; }
};

}  // namespace

TEST(VisionWire, ClientSendsGoldenVisionPositionEstimate) {
  core::SimClock clock;
  UdpSocket fc_side = UdpSocket::bind("127.0.0.1:0");
  UdpSocket companion = UdpSocket::connect("127.0.0.1:" + std::to_string(fc_side.localPort()));
  ArdupilotClient client(companion, clock);
  clock.advance(2.0);
  // ENU (1, 2, 3), yaw 0.3, captured at 1.5 s.
  client.sendVisionPose(core::Pose3::fromXyzYaw(1.0, 2.0, 3.0, 0.3), 1.5);

  std::uint8_t buf[512];
  std::size_t n = 0;
  for (int i = 0; i < 1000 && n == 0; ++i)
    n = fc_side.read(buf);
  ASSERT_GT(n, 0u);
  const std::vector<std::uint8_t> got(buf, buf + n);

  // Hand-built: header, payload usec, x y z (NED 2, 1, -3), roll, pitch, yaw (pi/2 - 0.3),
  // covariance[0] = NaN; the zero tail is truncated (len 36); CRC_EXTRA 158 (reference table).
  std::vector<std::uint8_t> want = {0xFD, 36, 0, 0, 0, 1, 197, 102, 0, 0};
  putLe<std::uint64_t>(want, 1'500'000);
  putLe<float>(want, 2.0f);
  putLe<float>(want, 1.0f);
  putLe<float>(want, -3.0f);
  putLe<float>(want, 0.0f);
  putLe<float>(want, 0.0f);
  putLe<float>(want, static_cast<float>(M_PI / 2 - 0.3));
  putLe<std::uint32_t>(want, 0x7FC00000u);  // quiet NaN
  std::vector<std::uint8_t> crc_in(want.begin() + 1, want.end());
  crc_in.push_back(158);
  const std::uint16_t crc = x25(crc_in);
  want.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  want.push_back(static_cast<std::uint8_t>(crc >> 8));
  EXPECT_EQ(got, want);

  // Decoded by our parser too: the ENU -> NED mapping.
  drivers::mavlink::Parser p;
  p.feed(got);
  drivers::mavlink::Message m;
  ASSERT_TRUE(p.next(m));
  const auto v = m.as<drivers::mavlink::VisionPositionEstimate>();
  ASSERT_TRUE(v);
  EXPECT_FLOAT_EQ(v->x, 2.0f);
  EXPECT_FLOAT_EQ(v->y, 1.0f);
  EXPECT_FLOAT_EQ(v->z, -3.0f);
  EXPECT_FLOAT_EQ(v->yaw, static_cast<float>(M_PI / 2 - 0.3));
  EXPECT_EQ(client.linkStats().vision_frames_sent, 1u);

  // Not sent: a NaN pose, a stamp going back.
  core::Pose3 bad = core::Pose3::fromXyzYaw(1.0, 2.0, 3.0, 0.3);
  bad.position.x() = std::nan("");
  client.sendVisionPose(bad, 1.6);
  client.sendVisionPose(core::Pose3::fromXyzYaw(1.0, 2.0, 3.0, 0.3), 1.4);
  EXPECT_EQ(client.linkStats().vision_frames_sent, 1u);
  EXPECT_EQ(client.linkStats().vision_rejected, 2u);
  EXPECT_DOUBLE_EQ(client.visionRateHz(), 1.0);
}

TEST(VisionWire, FramesTheLinkRefusedAreNotCounted) {
  core::SimClock clock;
  RefusingStream link;
  ArdupilotClient client(link, clock);
  for (int i = 0; i < 10; ++i) {
    clock.advance(0.05);
    client.sendVisionPose(core::Pose3::fromXyzYaw(0, 0, 1, 0), clock.now());
  }
  EXPECT_EQ(client.linkStats().vision_frames_sent, 0u);
  EXPECT_EQ(client.linkStats().frames_write_failed, 10u);
  EXPECT_DOUBLE_EQ(client.visionRateHz(), 0.0);
}

namespace {

constexpr double kStep = 0.005;

/// sim::Vehicle flown by SimArduCopter, client over loopback UDP, vision fed from the
/// vehicle's true pose plus `vision_offset`, `vision_latency_s` late, at 15 Hz.
struct FusionRig {
  robot::RobotProfile profile = robot::builtinM4Profile();
  sim::SimParams params = [] {
    sim::SimParams p;
    p.air.wind_enabled = false;
    return p;
  }();
  sim::Vehicle vehicle{profile, params, core::Pose2{0.0, 0.0, 0.0}, 0.0};
  sim::fc::VehicleAirframe airframe{vehicle};
  core::SimClock clock;
  UdpSocket fc_socket = UdpSocket::bind("127.0.0.1:0");
  UdpSocket client_socket =
      UdpSocket::connect("127.0.0.1:" + std::to_string(fc_socket.localPort()));
  std::unique_ptr<sim::fc::SimArduCopter> fc;
  std::unique_ptr<ArdupilotClient> client;
  bool feed_vision = true;
  core::Vec3 vision_offset = core::Vec3::Zero();
  double vision_yaw_offset = 0.0;
  double vision_latency_s = 0.1;
  double next_vision_s = 0.0;
  std::deque<std::pair<double, core::Pose3>> captured;
  std::vector<std::string> texts;

  explicit FusionRig(sim::fc::SimFcConfig cfg, drivers::mavlink::ClientConfig client_cfg = {}) {
    fc = std::make_unique<sim::fc::SimArduCopter>(fc_socket, airframe, clock, cfg);
    client = std::make_unique<ArdupilotClient>(client_socket, clock, client_cfg);
  }
  void tick() {
    clock.advance(kStep);
    vehicle.step(clock.nowNs(), kStep, 0.0);
    core::Pose3 seen = vehicle.pose();
    seen.position += vision_offset;
    seen.orientation = core::quatFromYaw(vision_yaw_offset) * seen.orientation;
    captured.emplace_back(clock.now(), seen);
    fc->update();
    client->update();
    for (const auto& e : client->takeEvents())
      if (e.type == robot::FlightEventType::kStatusText) texts.push_back(e.text);
    if (feed_vision && clock.now() >= next_vision_s) {
      while (captured.size() > 1 && captured[1].first <= clock.now() - vision_latency_s)
        captured.pop_front();
      client->sendVisionPose(captured.front().second, captured.front().first);
      next_vision_s += 1.0 / 15.0;
    }
  }
  bool runUntil(const std::function<bool()>& pred, double limit_s) {
    const double end = clock.now() + limit_s;
    while (clock.now() < end) {
      tick();
      if (pred()) return true;
    }
    return false;
  }
  bool ok(robot::CommandTicket t) {
    runUntil([&] { return client->commandStatus(t).done(); }, 10.0);
    return client->commandStatus(t).ok();
  }
  /// Morph, GUIDED, arm, take off to 1.5 m.
  void launch() {
    ASSERT_TRUE(runUntil([&] { return client->state().connected; }, 3.0));
    ASSERT_EQ(vehicle.requestMorph(robot::LocomotionMode::kAir), sim::MorphResult::kStarted);
    ASSERT_TRUE(runUntil([&] { return airframe.uasConfiguration(); }, 20.0));
    ASSERT_TRUE(ok(client->setGuided()));
    ASSERT_TRUE(ok(client->arm()));
    ASSERT_TRUE(ok(client->takeoff(1.5)));
    ASSERT_TRUE(runUntil([&] { return client->state().landed == LandedState::kInAir; }, 20.0));
  }
  /// Holds `target` (re-sent every cycle, as a follower does) for `seconds`.
  void hold(const core::Vec3& target, double seconds, std::optional<double> yaw = std::nullopt) {
    runUntil(
        [&] {
          client->goTo(target, yaw);
          return false;
        },
        seconds);
  }
};

sim::fc::SimFcConfig fusionOn() {
  sim::fc::SimFcConfig c;
  c.ext_nav = sim::fc::ExtNavConfig::externalNav();
  return c;
}

}  // namespace

TEST(VisionFusion, OffsetVisionMovesTheVehicleTheOtherWay) {
  FusionRig rig(fusionOn());
  rig.launch();
  if (HasFatalFailure()) return;
  rig.vision_offset = core::Vec3(0.5, 0.0, 0.0);  // vision says 0.5 m further east
  const core::Vec3 target(2.0, 1.0, 1.5);
  rig.hold(target, 25.0);
  // The controller believes the vision: the estimate sits on the target, truth 0.5 m west.
  const core::Vec3 truth = rig.vehicle.pose().position;
  EXPECT_NEAR(truth.x(), 1.5, 0.05);
  EXPECT_NEAR(truth.y(), 1.0, 0.05);
  EXPECT_NEAR(truth.z(), 1.5, 0.05);
  ASSERT_TRUE(rig.client->state().position);
  EXPECT_NEAR(rig.client->state().position->x(), 2.0, 0.05);
  EXPECT_NEAR(rig.client->state().position->y(), 1.0, 0.05);
  EXPECT_NEAR(rig.fc->extNav().positionError().x(), 0.5, 0.02);
  EXPECT_GT(rig.fc->extNav().posesFused(), 15 * 30);
  ASSERT_TRUE(rig.client->ekfFlags());
  EXPECT_TRUE(*rig.client->ekfFlags() & drivers::mavlink::ekf_flag::kPosHorizAbs);
  EXPECT_GE(rig.client->visionRateHz(), 14.0);
  EXPECT_EQ(rig.fc->parserStats().dropped(), 0u);
}

TEST(VisionFusion, OdometryIsFusedToo) {
  drivers::mavlink::ClientConfig cc;
  cc.vision_message = drivers::mavlink::VisionMessage::kOdometry;
  FusionRig rig(fusionOn(), cc);
  rig.launch();
  if (HasFatalFailure()) return;
  rig.vision_offset = core::Vec3(0.0, -0.4, 0.2);  // 0.4 m south, 0.2 m high
  rig.hold({1.0, 1.0, 1.5}, 20.0);
  EXPECT_NEAR(rig.vehicle.pose().position.y(), 1.4, 0.05);
  EXPECT_NEAR(rig.vehicle.pose().position.z(), 1.3, 0.05);
  ASSERT_TRUE(rig.client->state().position);
  EXPECT_NEAR(rig.client->state().position->y(), 1.0, 0.05);
  EXPECT_NEAR(rig.client->state().position->z(), 1.5, 0.05);
}

TEST(VisionFusion, VisionYawOffsetTurnsTheVehicle) {
  FusionRig rig(fusionOn());
  rig.launch();
  if (HasFatalFailure()) return;
  rig.vision_yaw_offset = 0.2;  // vision heading 0.2 rad left of the truth
  rig.hold({0.0, 0.0, 1.5}, 15.0, 1.0);
  EXPECT_NEAR(core::angleDiff(rig.vehicle.pose().yaw(), 0.8), 0.0, 0.03);
  ASSERT_TRUE(rig.client->state().yaw);
  EXPECT_NEAR(core::angleDiff(*rig.client->state().yaw, 1.0), 0.0, 0.03);
}

TEST(VisionFusion, EstimateGoesBadWhenVisionStops) {
  FusionRig rig(fusionOn());
  rig.launch();
  if (HasFatalFailure()) return;
  rig.hold({1.0, 0.0, 1.5}, 8.0);
  ASSERT_TRUE(rig.client->state().position);
  rig.feed_vision = false;
  const double stopped = rig.clock.now();
  // The FC: bad just after the 0.5 s timeout (the last pose arrived < 1/15 s before the stop).
  ASSERT_TRUE(rig.runUntil([&] { return !rig.fc->estimate().healthy; }, 2.0));
  const double fc_bad = rig.clock.now() - stopped;
  EXPECT_GT(fc_bad, 0.5 - 1.0 / 15.0 - 1e-6);
  EXPECT_LE(fc_bad, 0.5 + kStep + 1e-6);
  // The client: no position (EKF_STATUS_REPORT at 2 Hz, or LOCAL_POSITION_NED stops).
  ASSERT_TRUE(rig.runUntil([&] { return !rig.client->state().position; }, 2.0));
  EXPECT_LE(rig.clock.now() - stopped, 0.5 + 0.5 + 0.01);
  ASSERT_TRUE(rig.client->ekfFlags());
  EXPECT_TRUE(*rig.client->ekfFlags() & drivers::mavlink::ekf_flag::kConstPosMode);
  EXPECT_FALSE(*rig.client->ekfFlags() & drivers::mavlink::ekf_flag::kPosHorizAbs);
  // EKF failsafe (FS_EKF_ACTION = 1): LAND one second after the estimate went bad.
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().mode_name == "LAND"; }, 3.0));
  EXPECT_NEAR(rig.clock.now() - stopped, 0.5 + 1.0, 0.6);
  ASSERT_TRUE(
      rig.runUntil([&] { return rig.client->state().landed == LandedState::kOnGround; }, 30.0));
  bool timeout_text = false, failsafe_text = false;
  for (const auto& t : rig.texts) {
    timeout_text |= t.find("external nav timeout") != std::string::npos;
    failsafe_text |= t.find("EKF Failsafe") == 0;
  }
  EXPECT_TRUE(timeout_text);
  EXPECT_TRUE(failsafe_text);
  // Vision back: the estimate recovers, LOCAL_POSITION_NED flows again.
  rig.feed_vision = true;
  rig.next_vision_s = rig.clock.now();
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().position.has_value(); }, 2.0));
}

TEST(VisionFusion, ArmingNeedsAPositionEstimate) {
  FusionRig rig(fusionOn());
  rig.feed_vision = false;
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().connected; }, 3.0));
  ASSERT_EQ(rig.vehicle.requestMorph(robot::LocomotionMode::kAir), sim::MorphResult::kStarted);
  ASSERT_TRUE(rig.runUntil([&] { return rig.airframe.uasConfiguration(); }, 20.0));
  ASSERT_TRUE(rig.ok(rig.client->setGuided()));
  EXPECT_FALSE(rig.ok(rig.client->arm()));
  EXPECT_FALSE(rig.client->state().position);  // no LOCAL_POSITION_NED without an estimate
  bool prearm = false;
  for (const auto& t : rig.texts)
    prearm |= t == "PreArm: Need Position Estimate";
  EXPECT_TRUE(prearm);
  rig.feed_vision = true;
  rig.next_vision_s = rig.clock.now();
  rig.runUntil([] { return false; }, 1.0);
  EXPECT_TRUE(rig.ok(rig.client->arm()));
}

TEST(VisionFusion, FusionOffIgnoresVision) {
  FusionRig rig(sim::fc::SimFcConfig{});  // EK3_SRC1_* defaults: ground truth
  rig.launch();
  if (HasFatalFailure()) return;
  rig.vision_offset = core::Vec3(0.5, 0.0, 0.0);
  rig.hold({2.0, 1.0, 1.5}, 25.0);
  EXPECT_NEAR(rig.vehicle.pose().position.x(), 2.0, 0.05);
  ASSERT_TRUE(rig.client->state().position);
  EXPECT_NEAR(rig.client->state().position->x(), rig.vehicle.pose().position.x(), 0.01);
  EXPECT_GT(rig.fc->visionMessagesReceived(), 100);
  EXPECT_EQ(rig.fc->extNav().posesFused(), 0);
  // Without vision the estimate stays good.
  rig.feed_vision = false;
  rig.runUntil([] { return false; }, 2.0);
  EXPECT_TRUE(rig.fc->estimate().healthy);
  EXPECT_TRUE(rig.client->state().position);
}

// A position + velocity set-point (type_mask 0x0C00) over the real link: the simulated autopilot
// moves the target on with its velocity between set-points, also across an estimate shift (its
// re-sent target is the moved-on one, not the one received), and stops it GUID_TIMEOUT after
// the last set-point.
TEST(VisionFusion, AMovingTargetMovesOnAcrossAnEstimateShiftAndStopsAfterTheTimeout) {
  static_assert(drivers::mavlink::type_mask::kPosVelAccel == 0x0C00);
  static_assert(drivers::mavlink::type_mask::kPosVelAccelYaw == 0x0800);
  FusionRig rig(fusionOn());
  rig.launch();
  if (HasFatalFailure()) return;
  rig.hold({0.0, 0.0, 1.5}, 10.0);
  robot::GuidedSetpoint sp;
  sp.position = {0.0, 0.0, 1.5};
  sp.velocity = {0.3, 0.0, 0.0};
  rig.client->followSetpoint(sp);  // once, then nothing
  rig.runUntil([] { return false; }, 2.0);
  rig.vision_offset = core::Vec3(0.0, 0.2, 0.0);  // the estimate shifts sideways: a re-send
  rig.runUntil([] { return false; }, 1.5);
  // 3.5 s after the set-point, 2.5 s after it took effect: about 0.75 m on (the estimate's x).
  ASSERT_TRUE(rig.client->state().position);
  const double moving = rig.client->state().position->x();
  EXPECT_GT(moving, 0.5);
  rig.runUntil([] { return false; }, 8.0);
  // Stopped 3 s after it took effect: 0.9 m on, and still.
  const double stopped = rig.client->state().position->x();
  EXPECT_NEAR(stopped, 0.9, 0.15) << "moving " << moving;
  EXPECT_LT(rig.client->state().velocity.norm(), 0.05);
}
