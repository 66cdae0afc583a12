#pragma once
// A kinematic stand-in for the simulated vehicle's MCU face: wheels follow their set-points
// with an acceleration limit, joints move to their targets at a servo rate limit, the battery
// is a constant voltage and a current proportional to wheel effort. No body, no ground contact:
// it exists so the MCU link can be tested end to end before/without sim::Vehicle.

#include "sim/mcu/sim_base_hardware.hpp"

namespace morphnav::sim::mcu {

struct KinematicBaseParams {
  double wheel_accel = 40.0;  ///< rad/s^2
  double joint_rate = 1.5;    ///< rad/s (sim::JointSimParams default)
  double counts_per_rev = 4096.0;
  double battery_voltage = 22.2;    ///< V
  double idle_current = 0.5;        ///< A
  double current_per_rad_s = 0.05;  ///< A per rad/s of wheel speed, summed over wheels
};

class KinematicBase final : public SimBaseHardware {
 public:
  explicit KinematicBase(const KinematicBaseParams& params = KinematicBaseParams{});

  void setWheelSpeeds(const robot::WheelSpeeds& rad_per_s) override;
  EncoderCounts encoderCounts() const override;
  void setJointTarget(int joint, double rad) override;
  robot::JointAngles jointAngles() const override { return joints_; }
  double batteryVoltage() const override { return params_.battery_voltage; }
  double batteryCurrent() const override;

  void step(double dt);
  const robot::WheelSpeeds& wheelSpeeds() const { return speeds_; }
  const robot::WheelSpeeds& wheelCommand() const { return command_; }
  const robot::JointAngles& jointTargets() const { return targets_; }
  void setJointAngles(const robot::JointAngles& q) { joints_ = targets_ = q; }
  /// A jammed joint stops where it is (for morph-failure tests).
  void jamJoint(int joint) { jammed_[joint] = true; }

 private:
  KinematicBaseParams params_;
  robot::WheelSpeeds command_{}, speeds_{};
  std::array<double, robot::kWheelCount> wheel_angle_{};
  robot::JointAngles joints_{}, targets_{};
  std::array<bool, robot::kJointCount> jammed_{};
};

}  // namespace morphnav::sim::mcu
