#include "sim/ground_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace morphnav::sim {
namespace {
double towards(double current, double target, double max_delta) {
  return current + std::clamp(target - current, -max_delta, max_delta);
}
}  // namespace

GroundVehicle::GroundVehicle(const robot::RobotProfile& profile, const GroundSimParams& params,
                             std::uint64_t seed)
    : limits_(profile.ground),
      params_(params),
      radius_(0.5 * profile.wheel_diameter),
      rng_(makeRng(seed, RngStream::kGroundSlip)) {}

void GroundVehicle::setWheelSpeeds(const robot::WheelSpeeds& rad_per_s) {
  for (int i = 0; i < robot::kWheelCount; ++i)
    command_[i] = std::isfinite(rad_per_s[i]) ? rad_per_s[i] : 0.0;
}

void GroundVehicle::halt() {
  command_ = {};
  wheel_ = {};
  body_ = {};
}

Twist2 GroundVehicle::step(double dt) {
  // Each side's wheels are rigidly coupled through the ground: the side moves at their mean.
  const double left = 0.5 * (command_[0] + command_[2]) * radius_;
  const double right = 0.5 * (command_[1] + command_[3]) * radius_;
  const double track = limits_.track_width * params_.track_scrub_factor;
  const double v_cmd =
      std::clamp(0.5 * (left + right), -limits_.max_reverse_speed, limits_.max_speed);
  const double w_cmd =
      std::clamp((right - left) / track, -limits_.max_yaw_rate, limits_.max_yaw_rate);
  wheel_.linear = towards(wheel_.linear, v_cmd, limits_.max_accel * dt);
  wheel_.angular = towards(wheel_.angular, w_cmd, limits_.max_yaw_accel * dt);

  // Slip (Gauss-Markov, exact discretisation) only ever loses motion: traction, not thrust.
  const double a = std::exp(-dt / params_.slip_time_constant_s);
  const double b = std::sqrt(1.0 - a * a);
  slip_v_ = a * slip_v_ + b * rng_.gaussian(params_.slip_sigma);
  slip_w_ = a * slip_w_ + b * rng_.gaussian(params_.yaw_slip_sigma);
  body_.linear = wheel_.linear * (1.0 - std::min(std::abs(slip_v_), params_.max_slip));
  body_.angular = wheel_.angular * (1.0 - std::min(std::abs(slip_w_), params_.max_slip));

  const auto speeds = wheelSpeeds();
  for (int i = 0; i < robot::kWheelCount; ++i)
    wheel_angle_[i] += speeds[i] * dt;
  return body_;
}

robot::WheelSpeeds GroundVehicle::wheelSpeeds() const {
  const double track = limits_.track_width * params_.track_scrub_factor;
  const double left = (wheel_.linear - 0.5 * wheel_.angular * track) / radius_;
  const double right = (wheel_.linear + 0.5 * wheel_.angular * track) / radius_;
  return {left, right, left, right};
}

EncoderCounts GroundVehicle::encoderCounts() const {
  EncoderCounts counts{};
  const double per_rad = params_.encoder_counts_per_rev / (2.0 * core::kPi);
  for (int i = 0; i < robot::kWheelCount; ++i)
    counts[i] = static_cast<std::int64_t>(std::floor(wheel_angle_[i] * per_rad));
  return counts;
}

bool GroundVehicle::moving(double tolerance) const {
  return std::abs(wheel_.linear) > tolerance || std::abs(wheel_.angular) > tolerance;
}

}  // namespace morphnav::sim
