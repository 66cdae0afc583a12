#include "sim/mcu/kinematic_base.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace morphnav::sim::mcu {
namespace {

double approach(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}

}  // namespace

KinematicBase::KinematicBase(const KinematicBaseParams& params) : params_(params) {}

void KinematicBase::setWheelSpeeds(const robot::WheelSpeeds& rad_per_s) {
  for (int w = 0; w < robot::kWheelCount; ++w)
    command_[w] = std::isfinite(rad_per_s[w]) ? rad_per_s[w] : 0.0;
}

EncoderCounts KinematicBase::encoderCounts() const {
  EncoderCounts c{};
  const double per_rad = params_.counts_per_rev / (2.0 * std::numbers::pi);
  for (int w = 0; w < robot::kWheelCount; ++w)
    c[w] = static_cast<std::int64_t>(std::floor(wheel_angle_[w] * per_rad));
  return c;
}

void KinematicBase::setJointTarget(int joint, double rad) {
  if (joint < 0 || joint >= robot::kJointCount || !std::isfinite(rad)) return;
  targets_[joint] = rad;
}

double KinematicBase::batteryCurrent() const {
  double effort = 0.0;
  for (double s : speeds_)
    effort += std::abs(s);
  return params_.idle_current + params_.current_per_rad_s * effort;
}

void KinematicBase::step(double dt) {
  if (!(dt > 0.0)) return;
  for (int w = 0; w < robot::kWheelCount; ++w) {
    const double before = speeds_[w];
    speeds_[w] = approach(before, command_[w], params_.wheel_accel * dt);
    wheel_angle_[w] += 0.5 * (before + speeds_[w]) * dt;  // trapezoid: exact for constant accel
  }
  for (int j = 0; j < robot::kJointCount; ++j) {
    if (!jammed_[j]) joints_[j] = approach(joints_[j], targets_[j], params_.joint_rate * dt);
  }
}

}  // namespace morphnav::sim::mcu
