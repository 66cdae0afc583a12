// End to end on the simulator's vehicle: host driver -> SerialPort -> kernel pty -> firmware
// core (SimulatedMcu) -> VehicleBaseHardware -> sim::Vehicle (skid-steer with slip, joints).

#include <gtest/gtest.h>
#include <poll.h>

#include <cmath>
#include <numbers>

#include "drivers/mcu/mcu_base_controller.hpp"
#include "drivers/transport/pty_pair.hpp"
#include "drivers/transport/serial_port.hpp"
#include "sim/mcu/simulated_mcu.hpp"
#include "sim/mcu/vehicle_base_hardware.hpp"

using namespace morphnav;
using namespace morphnav::drivers::mcu;
using robot::CommandState;
using robot::LocomotionMode;

namespace {

class OnVehicle : public ::testing::Test {
 protected:
  OnVehicle()
      : profile(robot::builtinM4Profile()),
        vehicle(profile, sim::SimParams{}, core::Pose2{}, 0.0),
        hal(vehicle),
        port(pty.slavePath(), 115200),
        driver(port, clock, McuLinkConfig::fromProfile(profile)),
        mcu(hal, clock, pty) {}

  void stepMs(int ms) {
    for (int i = 0; i < ms; ++i) {
      clock.advanceNs(1'000'000);
      if (clock.nowNs() % 5'000'000 == 0) vehicle.step(clock.nowNs(), 0.005, 0.0);  // 200 Hz
      mcu.update();
      driver.update();
      for (int guard = 0; guard < 1000; ++guard) {  // wait for the kernel to deliver
        if (driver.stats().bytes_rx == mcu.bytesTx() && mcu.bytesRx() == driver.stats().bytes_tx)
          break;
        pollfd fds[2] = {{port.fd(), POLLIN, 0}, {pty.masterFd(), POLLIN, 0}};
        ::poll(fds, 2, 100);
        mcu.update();
        driver.update();
      }
    }
  }
  void drive(double v, double omega, int ms) {
    const auto w =
        robot::unicycleToWheels(v, omega, profile.ground.track_width, 0.5 * profile.wheel_diameter);
    for (int t = 0; t < ms; t += 20) {
      driver.setWheelVelocities(w);
      stepMs(20);
    }
  }

  core::SimClock clock;
  robot::RobotProfile profile;
  sim::Vehicle vehicle;
  sim::mcu::VehicleBaseHardware hal;
  drivers::PtyPair pty;
  drivers::SerialPort port;
  McuBaseController driver;
  sim::mcu::SimulatedMcu mcu;
};

}  // namespace

TEST_F(OnVehicle, DrivesTheVehicleAndOdometryFollowsItsEncoders) {
  drive(0.4, 0.0, 2000);
  stepMs(600);  // watchdog stops the wheels 200 ms after the last command
  EXPECT_EQ(vehicle.ground().commandedWheelSpeeds(), (robot::WheelSpeeds{}));
  const double x = vehicle.pose().position.x();
  EXPECT_GT(x, 0.6);  // ~0.4 m/s for ~2 s, minus acceleration and slip
  EXPECT_LT(x, 0.9);
  // Odometry is exactly what the encoders say; the body moved that minus wheel slip.
  const auto counts = vehicle.encoderCounts();
  const double r = 0.5 * profile.wheel_diameter;
  const double per_count = 2.0 * std::numbers::pi / 4096.0 * r;
  const double enc_x = 0.25 * (counts[0] + counts[1] + counts[2] + counts[3]) * per_count;
  const auto& odom = driver.status().odometry;
  EXPECT_NEAR(odom.pose.x, enc_x, 1e-9);
  EXPECT_NEAR(odom.pose.x, x, 0.15 * x);
  EXPECT_NEAR(driver.status().battery_voltage, vehicle.battery().voltage(), 1e-3);
}

TEST_F(OnVehicle, MorphsTheVehicleToUasAndBack) {
  stepMs(40);
  auto t = driver.morphTo(LocomotionMode::kAir);
  stepMs(2000);
  ASSERT_EQ(driver.commandStatus(t).state, CommandState::kAccepted)
      << driver.commandStatus(t).detail;
  stepMs(40);
  EXPECT_EQ(vehicle.morphState().configuration, LocomotionMode::kAir);
  EXPECT_NEAR(vehicle.box().width, profile.uas.width, 1e-6);
  EXPECT_EQ(driver.status().configuration, LocomotionMode::kAir);
  // In UAS the vehicle ignores wheel commands.
  drive(0.4, 0.0, 200);
  EXPECT_EQ(vehicle.ground().commandedWheelSpeeds(), (robot::WheelSpeeds{}));
  t = driver.morphTo(LocomotionMode::kGround);
  stepMs(2000);
  ASSERT_EQ(driver.commandStatus(t).state, CommandState::kAccepted);
  EXPECT_EQ(vehicle.morphState().configuration, LocomotionMode::kGround);
  EXPECT_EQ(driver.stats().decoder.rejected(), 0u);
}
