#pragma once
// Skid-steer drive of the UGV configuration: four wheel-speed set-points (FL FR RL RR, rad/s,
// as the MCU drives the motors) become a unicycle (v, omega) limited by the profile's speed,
// yaw-rate and acceleration limits. The wheels turn at the limited speeds (what the encoders
// count); the body moves by the wheel motion minus random slip.

#include <array>
#include <cstdint>

#include "robot/base_controller.hpp"
#include "robot/robot_profile.hpp"
#include "sim/rng.hpp"
#include "sim/sim_params.hpp"

namespace morphnav::sim {

using EncoderCounts = std::array<std::int64_t, robot::kWheelCount>;

struct Twist2 {
  double linear = 0.0;   ///< m/s, body x
  double angular = 0.0;  ///< rad/s, about z
};

class GroundVehicle {
 public:
  GroundVehicle(const robot::RobotProfile& profile, const GroundSimParams& params,
                std::uint64_t seed);

  /// Wheel velocity set-points (rad/s); non-finite entries are treated as 0.
  void setWheelSpeeds(const robot::WheelSpeeds& rad_per_s);
  const robot::WheelSpeeds& commandedWheelSpeeds() const { return command_; }
  /// Zeroes the command and the motion at once (blocked by an obstacle, or mode change).
  void halt();

  /// Advances by dt; returns the body twist (after slip) over the step.
  Twist2 step(double dt);

  /// Wheel-level twist: limited, before slip (never exceeds the profile's limits).
  const Twist2& wheelTwist() const { return wheel_; }
  /// Body twist of the last step (after slip).
  const Twist2& bodyTwist() const { return body_; }
  /// Actual wheel speeds, rad/s (FL FR RL RR).
  robot::WheelSpeeds wheelSpeeds() const;
  /// Cumulative quadrature counts per wheel; forward rotation counts up.
  EncoderCounts encoderCounts() const;
  const std::array<double, robot::kWheelCount>& wheelAngles() const { return wheel_angle_; }
  bool moving(double tolerance = 1e-3) const;
  double wheelRadius() const { return radius_; }

 private:
  const robot::GroundLimits limits_;
  const GroundSimParams params_;
  const double radius_;
  robot::WheelSpeeds command_{};
  Twist2 wheel_, body_;
  std::array<double, robot::kWheelCount> wheel_angle_{};
  double slip_v_ = 0.0, slip_w_ = 0.0;  // Gauss-Markov slip states
  Rng rng_;
};

}  // namespace morphnav::sim
