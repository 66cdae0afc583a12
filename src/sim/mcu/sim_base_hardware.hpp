#pragma once
// What the simulated MCU needs from the simulated robot: the "MCU face" of the vehicle in SI
// units. The firmware's McuHardware is implemented on top of this (SimMcuHardware), so any
// simulated vehicle plugs in by implementing these few calls.

#include <array>
#include <cstdint>

#include "robot/base_controller.hpp"

namespace morphnav::sim::mcu {

using EncoderCounts = std::array<std::int64_t, robot::kWheelCount>;

class SimBaseHardware {
 public:
  virtual ~SimBaseHardware() = default;
  /// Wheel velocity set-points, rad/s (FL FR RL RR), positive forward.
  virtual void setWheelSpeeds(const robot::WheelSpeeds& rad_per_s) = 0;
  /// Cumulative encoder counts, forward counts up (counts_per_rev agreed with the host driver).
  virtual EncoderCounts encoderCounts() const = 0;
  /// Servo target; the joint moves there at its rate limit.
  virtual void setJointTarget(int joint, double rad) = 0;
  virtual robot::JointAngles jointAngles() const = 0;
  virtual double batteryVoltage() const = 0;  ///< V
  virtual double batteryCurrent() const = 0;  ///< A, positive = discharging
};

}  // namespace morphnav::sim::mcu
