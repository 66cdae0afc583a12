#pragma once
// The eight hip joints (two per leg, legs FL FR RL RR; joint 2k is the leg's abduction, 2k+1
// its forward/backward swing) and the timed morph between the UGV and UAS configurations.
// In UGV every joint is at 0 (legs down, wheels on the ground); in UAS the legs are abducted
// to the side by pi/2 (left legs +, right legs -) so the shrouded propellers face up, which
// doubles the width (0.35 -> 0.70 m, profile Table I).

#include <optional>

#include "robot/base_controller.hpp"
#include "robot/locomotion_mode.hpp"
#include "robot/robot_profile.hpp"
#include "sim/sim_params.hpp"

namespace morphnav::sim {

/// Joint angles of a configuration (kGround, kAir; kMip has none yet: returns UGV).
robot::JointAngles jointConfiguration(robot::LocomotionMode mode);

class JointSystem {
 public:
  JointSystem(const robot::RobotProfile& profile, const JointSimParams& params);

  /// Individual targets (the MCU drives them); refused (false) during a timed morph or for a
  /// bad index / non-finite angle.
  bool setTarget(int joint, double rad);
  bool setTargets(const robot::JointAngles& rad);
  /// Starts the timed transition to `mode` (the caller checks that the robot may morph).
  void startMorph(robot::LocomotionMode mode);
  /// Snaps every joint to a configuration (initial state).
  void setConfiguration(robot::LocomotionMode mode);

  void step(double dt);

  const robot::JointAngles& angles() const { return angles_; }
  const robot::JointAngles& targets() const { return targets_; }
  bool morphing() const { return morph_target_.has_value(); }
  std::optional<robot::LocomotionMode> morphTarget() const { return morph_target_; }
  /// 0 at the start of the running morph, 1 at its end (1 when not morphing).
  double morphProgress() const;
  /// The configuration the joints are in (within tolerance), if any.
  std::optional<robot::LocomotionMode> configuration() const { return configuration_; }
  /// 0 = UGV posture, 1 = UAS posture (mean abduction): drives the footprint in between.
  double spread() const;
  /// Servo electrical power over the last step, W.
  double powerW() const { return power_w_; }
  double morphDuration(robot::LocomotionMode to) const;

 private:
  void updateConfiguration();

  const robot::RobotProfile profile_;
  const JointSimParams params_;
  robot::JointAngles angles_{}, targets_{};
  robot::JointAngles morph_start_{};
  std::optional<robot::LocomotionMode> morph_target_;
  std::optional<robot::LocomotionMode> configuration_ = robot::LocomotionMode::kGround;
  double morph_elapsed_ = 0.0;
  double morph_duration_ = 0.0;
  double power_w_ = 0.0;
};

}  // namespace morphnav::sim
