#include "sim/joints.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace morphnav::sim {
namespace {
constexpr double kConfigTolerance = 0.02;  // rad: "in configuration"

// Minimum-jerk profile: zero velocity and acceleration at both ends (servo-friendly).
double minimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}
}  // namespace

robot::JointAngles jointConfiguration(robot::LocomotionMode mode) {
  robot::JointAngles q{};
  if (mode == robot::LocomotionMode::kAir) {
    // Legs FL FR RL RR: abduction of left legs +pi/2, right legs -pi/2.
    q[0] = core::kHalfPi;
    q[2] = -core::kHalfPi;
    q[4] = core::kHalfPi;
    q[6] = -core::kHalfPi;
  }
  return q;
}

JointSystem::JointSystem(const robot::RobotProfile& profile, const JointSimParams& params)
    : profile_(profile), params_(params) {}

bool JointSystem::setTarget(int joint, double rad) {
  if (morphing() || joint < 0 || joint >= robot::kJointCount || !std::isfinite(rad)) return false;
  targets_[joint] = std::clamp(rad, -core::kPi, core::kPi);
  return true;
}

bool JointSystem::setTargets(const robot::JointAngles& rad) {
  if (morphing()) return false;
  for (double a : rad)
    if (!std::isfinite(a)) return false;
  for (int i = 0; i < robot::kJointCount; ++i)
    targets_[i] = std::clamp(rad[i], -core::kPi, core::kPi);
  return true;
}

double JointSystem::morphDuration(robot::LocomotionMode to) const {
  return to == robot::LocomotionMode::kAir ? profile_.power_inputs.morph_time_to_uas_s
                                           : profile_.power_inputs.morph_time_to_ugv_s;
}

void JointSystem::startMorph(robot::LocomotionMode mode) {
  morph_target_ = mode;
  morph_start_ = angles_;
  morph_elapsed_ = 0.0;
  morph_duration_ = morphDuration(mode);
}

void JointSystem::setConfiguration(robot::LocomotionMode mode) {
  angles_ = targets_ = jointConfiguration(mode);
  morph_target_.reset();
  updateConfiguration();
}

double JointSystem::morphProgress() const {
  if (!morphing()) return 1.0;
  return std::clamp(morph_elapsed_ / morph_duration_, 0.0, 1.0);
}

double JointSystem::spread() const {
  double sum = 0.0;
  for (int leg = 0; leg < 4; ++leg)
    sum += std::min(1.0, std::abs(angles_[2 * leg]) / core::kHalfPi);
  return sum / 4.0;
}

void JointSystem::step(double dt) {
  const auto& in = profile_.power_inputs;
  if (morphing()) {
    morph_elapsed_ += dt;
    const robot::JointAngles goal = jointConfiguration(*morph_target_);
    const double s = minimumJerk(morph_elapsed_ / morph_duration_);
    for (int i = 0; i < robot::kJointCount; ++i)
      targets_[i] = morph_start_[i] + s * (goal[i] - morph_start_[i]);
  }
  // Servos follow their targets at the rate limit.
  const double spread_before = spread();
  const double max_step = params_.servo_rate_limit_rps * dt;
  int moving = 0;
  for (int i = 0; i < robot::kJointCount; ++i) {
    const double delta = std::clamp(targets_[i] - angles_[i], -max_step, max_step);
    angles_[i] += delta;
    if (std::abs(delta) > params_.servo_move_threshold_rps * dt) ++moving;
  }
  const int servos = std::min(profile_.joint_servos, robot::kJointCount);
  if (morphing()) {
    // Every servo works for the whole morph (the profile's C_t = n P_s t_t).
    const double p = *morph_target_ == robot::LocomotionMode::kAir ? in.servo_power_to_uas_w
                                                                   : in.servo_power_to_ugv_w;
    power_w_ = servos * p;
  } else if (const double ds = spread() - spread_before; std::abs(ds) > 1e-9) {
    // The legs spreading or folding (the MCU's morph ramp): a morph, with every servo working
    // as the profile's C_t assumes, at the power of its direction.
    power_w_ = servos * (ds > 0.0 ? in.servo_power_to_uas_w : in.servo_power_to_ugv_w);
  } else {
    const int held = std::max(0, servos - moving);
    power_w_ = moving * in.servo_power_to_uas_w + held * in.joint_hold_power_w;
  }
  if (morphing() && morph_elapsed_ >= morph_duration_ - 1e-9) {
    const robot::JointAngles goal = jointConfiguration(*morph_target_);
    bool done = true;
    for (int i = 0; i < robot::kJointCount; ++i)
      done = done && std::abs(angles_[i] - goal[i]) < 1e-6;
    if (done) morph_target_.reset();
  }
  updateConfiguration();
}

void JointSystem::updateConfiguration() {
  configuration_.reset();
  if (morphing()) return;
  for (auto mode : {robot::LocomotionMode::kGround, robot::LocomotionMode::kAir}) {
    const robot::JointAngles q = jointConfiguration(mode);
    bool match = true;
    for (int i = 0; i < robot::kJointCount; ++i)
      match = match && std::abs(angles_[i] - q[i]) < kConfigTolerance;
    if (match) configuration_ = mode;
  }
}

}  // namespace morphnav::sim
