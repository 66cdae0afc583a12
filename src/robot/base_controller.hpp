#pragma once
// The executive's view of the wheel/joint microcontroller (Arduino Due in the paper).
// Implemented by the MCU serial driver (drivers/mcu); the simulator runs the MCU firmware over
// a pty, so the executive always talks to the real driver.

#include <array>
#include <cstdint>

#include "core/geometry.hpp"
#include "robot/command_status.hpp"
#include "robot/locomotion_mode.hpp"

namespace morphnav::robot {

inline constexpr int kWheelCount = 4;  ///< order: front-left, front-right, rear-left, rear-right
inline constexpr int kJointCount = 8;

using WheelSpeeds = std::array<double, kWheelCount>;  ///< rad/s, positive drives forward
using JointAngles = std::array<double, kJointCount>;  ///< rad

struct WheelOdometry {
  core::Pose2 pose;      ///< integrated from encoders, odom frame
  double linear = 0.0;   ///< m/s
  double angular = 0.0;  ///< rad/s
};

struct BaseStatus {
  bool connected = false;
  LocomotionMode configuration = LocomotionMode::kGround;  ///< as reported by the MCU
  bool morphing = false;
  JointAngles joints{};
  WheelSpeeds wheel_speeds{};
  WheelOdometry odometry;
  double battery_voltage = 0.0;
  double battery_current = 0.0;
  std::uint32_t fault_bits = 0;
  double last_status_s = -1.0;
};

class BaseController {
 public:
  virtual ~BaseController() = default;

  virtual void update() = 0;
  virtual const BaseStatus& status() const = 0;

  /// Wheel velocity set-points; the MCU stops the wheels if they stop arriving (watchdog).
  virtual void setWheelVelocities(const WheelSpeeds& rad_per_s) = 0;
  virtual void setJointTargets(const JointAngles& rad) = 0;
  /// Starts a morph; the ticket is accepted when the MCU reports completion.
  virtual CommandTicket morphTo(LocomotionMode target) = 0;
  virtual CommandStatus commandStatus(CommandTicket ticket) const = 0;
};

/// Skid-steer kinematics: unicycle (v, omega) -> wheel speeds for `track_width`, `wheel_radius`.
WheelSpeeds unicycleToWheels(double v, double omega, double track_width, double wheel_radius);

}  // namespace morphnav::robot
