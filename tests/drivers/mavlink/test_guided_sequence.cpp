// The guided-mode client against the simulated ArduCopter over real loopback UDP sockets.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "core/clock.hpp"
#include "drivers/mavlink/ardupilot_client.hpp"
#include "drivers/transport/udp_socket.hpp"
#include "kinematic_airframe_double.hpp"
#include "robot/robot_profile.hpp"
#include "sim/fc/sim_arducopter.hpp"
#include "sim/fc/vehicle_airframe.hpp"
#include "sim/vehicle.hpp"

using namespace morphnav;
using drivers::UdpSocket;
using drivers::mavlink::ArdupilotClient;
using robot::CommandState;
using robot::LandedState;

namespace {

constexpr double kStep = 0.005;

struct Rig {
  core::SimClock clock;
  UdpSocket fc_socket = UdpSocket::bind("127.0.0.1:0");
  UdpSocket client_socket =
      UdpSocket::connect("127.0.0.1:" + std::to_string(fc_socket.localPort()));
  std::function<void(double)> step_airframe;
  std::unique_ptr<sim::fc::SimArduCopter> fc;
  std::unique_ptr<ArdupilotClient> client;
  double next_vision_s = 0.0;
  bool feed_vision = false;
  std::function<core::Pose3()> pose;

  Rig(sim::fc::Airframe& airframe, std::function<void(double)> step) : step_airframe(step) {
    fc = std::make_unique<sim::fc::SimArduCopter>(fc_socket, airframe, clock);
    client = std::make_unique<ArdupilotClient>(client_socket, clock);
  }
  void tick() {
    clock.advance(kStep);
    step_airframe(kStep);
    fc->update();
    client->update();
    if (feed_vision && clock.now() >= next_vision_s) {
      client->sendVisionPose(pose(), clock.now());
      next_vision_s += 0.1;  // 10 Hz
    }
  }
  /// Ticks until pred() holds or `limit_s` of simulated time passes.
  bool runUntil(const std::function<bool()>& pred, double limit_s) {
    const double end = clock.now() + limit_s;
    while (clock.now() < end) {
      tick();
      if (pred()) return true;
    }
    return false;
  }
  robot::CommandStatus await(robot::CommandTicket t, double limit_s = 10.0) {
    runUntil([&] { return client->commandStatus(t).done(); }, limit_s);
    return client->commandStatus(t);
  }
};

}  // namespace

TEST(GuidedSequence, FullFlightOnSimulatorVehicle) {
  const robot::RobotProfile profile = robot::builtinM4Profile();
  sim::SimParams params;
  params.air.wind_enabled = false;
  sim::Vehicle vehicle(profile, params, core::Pose2{0.0, 0.0, 0.0}, 0.0);
  std::int64_t now_ns = 0;
  sim::fc::VehicleAirframe airframe(vehicle);
  Rig rig(airframe, [&](double dt) {
    now_ns += core::secondsToNs(dt);
    vehicle.step(now_ns, dt, 0.0);
  });
  rig.pose = [&] { return vehicle.pose(); };
  rig.feed_vision = true;

  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().connected; }, 3.0));
  EXPECT_EQ(rig.client->state().mode_name, "STABILIZE");

  // Rejections: arming in UGV configuration, take-off while disarmed.
  auto st = rig.await(rig.client->arm());
  EXPECT_EQ(st.state, CommandState::kRejected);
  EXPECT_EQ(st.detail, "MAV_RESULT_FAILED");
  st = rig.await(rig.client->takeoff(1.5));
  EXPECT_EQ(st.state, CommandState::kRejected);
  EXPECT_EQ(st.detail, "MAV_RESULT_FAILED");
  bool prearm_text = false;
  for (const auto& e : rig.client->takeEvents())
    if (e.type == robot::FlightEventType::kStatusText && e.text.find("PreArm") == 0)
      prearm_text = true;
  EXPECT_TRUE(prearm_text);

  // Morph to UAS (the MCU's job; done on the simulator directly here).
  ASSERT_EQ(vehicle.requestMorph(robot::LocomotionMode::kAir), sim::MorphResult::kStarted);
  ASSERT_TRUE(rig.runUntil([&] { return airframe.uasConfiguration(); }, 20.0));

  EXPECT_TRUE(rig.await(rig.client->setGuided()).ok());
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().mode_name == "GUIDED"; }, 2.0));
  // Take-off in GUIDED but disarmed is refused too.
  EXPECT_EQ(rig.await(rig.client->takeoff(1.5)).detail, "MAV_RESULT_FAILED");
  EXPECT_TRUE(rig.await(rig.client->arm()).ok());
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().armed; }, 2.0));
  EXPECT_TRUE(rig.await(rig.client->takeoff(1.5)).ok());
  ASSERT_TRUE(
      rig.runUntil([&] { return rig.client->state().landed == LandedState::kInAir; }, 20.0));
  ASSERT_TRUE(rig.client->state().position);
  EXPECT_NEAR(rig.client->state().position->z(), 1.5, 0.3);

  const core::Vec3 targets[] = {{2.0, 0.0, 1.5}, {2.0, 2.0, 2.0}, {0.0, 1.0, 1.5}};
  for (const core::Vec3& t : targets) {
    const bool reached = rig.runUntil(
        [&] {
          rig.client->goTo(t, std::nullopt);  // re-sent every cycle, as a follower would
          return (*rig.client->state().position - t).norm() < 0.25 &&
                 (vehicle.pose().position - t).norm() < 0.3;
        },
        30.0);
    ASSERT_TRUE(reached) << "target " << t.transpose();
  }
  // ENU on both sides: the client's view matches the simulator's ground truth.
  EXPECT_NEAR(rig.client->state().position->x(), vehicle.pose().position.x(), 0.1);
  EXPECT_NEAR(rig.client->state().position->y(), vehicle.pose().position.y(), 0.1);

  EXPECT_TRUE(rig.await(rig.client->land()).ok());
  ASSERT_TRUE(
      rig.runUntil([&] { return rig.client->state().landed == LandedState::kOnGround; }, 30.0));
  EXPECT_EQ(rig.client->state().mode_name, "LAND");
  EXPECT_TRUE(rig.await(rig.client->disarm()).ok());
  ASSERT_TRUE(rig.runUntil([&] { return !rig.client->state().armed; }, 2.0));
  EXPECT_NEAR(vehicle.pose().position.z(), 0.0, 0.05);

  // Streams as requested, battery and vision feed.
  EXPECT_NEAR(rig.fc->intervals().at(32), 0.1, 1e-9);
  EXPECT_NEAR(rig.fc->intervals().at(245), 0.5, 1e-9);
  EXPECT_GT(rig.client->state().battery_voltage, 15.0);
  EXPECT_GE(rig.client->state().battery_remaining_pct, 0);
  EXPECT_GE(rig.client->visionRateHz(), 4.0);
  EXPECT_GT(rig.fc->visionMessagesReceived(), 100);
  EXPECT_EQ(rig.client->parserStats().dropped(), 0u);
  EXPECT_EQ(rig.fc->parserStats().dropped(), 0u);
}

TEST(GuidedSequence, CommandTimesOutWhenAcksAreDropped) {
  morphnav::testing::KinematicAirframeDouble airframe;
  Rig rig(airframe, [&](double dt) { airframe.step(dt); });
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().connected; }, 3.0));
  rig.runUntil([] { return false; }, 1.0);  // let the stream requests finish
  rig.fc->faults().drop_acks = true;
  const int dropped_before = rig.fc->acksDropped();
  const double t0 = rig.clock.now();
  const auto st = rig.await(rig.client->setGuided(), 20.0);
  EXPECT_EQ(st.state, CommandState::kTimedOut);
  EXPECT_NE(st.detail.find("3 attempts"), std::string::npos) << st.detail;
  EXPECT_EQ(rig.fc->acksDropped() - dropped_before, 3);  // first try + 2 retries
  EXPECT_NEAR(rig.clock.now() - t0, 3 * 1.5, 0.02);      // sim time: 3 x command_timeout
  // The endpoint executed the command even though the ack was lost.
  EXPECT_EQ(rig.fc->customMode(), 4u);
}

TEST(GuidedSequence, RetryRecoversFromOneLostAck) {
  morphnav::testing::KinematicAirframeDouble airframe;
  Rig rig(airframe, [&](double dt) { airframe.step(dt); });
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().connected; }, 3.0));
  rig.runUntil([] { return false; }, 1.0);
  rig.fc->faults().drop_next_acks = 1;
  EXPECT_TRUE(rig.await(rig.client->setGuided(), 20.0).ok());
}

TEST(GuidedSequence, ArmRefusedInUgvConfigurationAndLinkLoss) {
  morphnav::testing::KinematicAirframeDouble airframe;
  airframe.uas = false;
  Rig rig(airframe, [&](double dt) { airframe.step(dt); });
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().connected; }, 3.0));
  EXPECT_EQ(rig.await(rig.client->arm()).detail, "MAV_RESULT_FAILED");
  EXPECT_FALSE(airframe.state().armed);

  rig.client->takeEvents();
  rig.fc->faults().mute = true;
  ASSERT_TRUE(rig.runUntil([&] { return !rig.client->state().connected; }, 10.0));
  bool lost = false;
  for (const auto& e : rig.client->takeEvents())
    lost |= e.type == robot::FlightEventType::kLinkLost;
  EXPECT_TRUE(lost);
  // A command while the link is down times out instead of hanging.
  EXPECT_EQ(rig.await(rig.client->setGuided(), 20.0).state, CommandState::kTimedOut);
  rig.fc->faults().mute = false;
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().connected; }, 3.0));
}

TEST(GuidedSequence, MessageIntervalsHonoured) {
  morphnav::testing::KinematicAirframeDouble airframe;
  Rig rig(airframe, [&](double dt) { airframe.step(dt); });
  ASSERT_TRUE(rig.runUntil([&] { return rig.client->state().connected; }, 3.0));
  rig.runUntil([] { return false; }, 1.0);
  const auto before = rig.client->parserStats().frames();
  const auto hb_and_all = [&] { return rig.client->parserStats().frames() - before; };
  rig.runUntil([] { return false; }, 10.0);
  // 10 s at LOCAL_POSITION_NED 10 Hz + ATTITUDE 10 Hz + EXT_SYS_STATE 2 Hz + BATTERY 1 Hz +
  // EKF_STATUS_REPORT 2 Hz + HEARTBEAT 1 Hz = 260 frames.
  EXPECT_NEAR(static_cast<double>(hb_and_all()), 260.0, 3.0);
}
