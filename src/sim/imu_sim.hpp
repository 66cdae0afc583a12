#pragma once
// IMU (the D455's BMI055, at the camera): specific force and angular rate in the IMU frame
// (aligned with the body FLU frame), white noise plus a bias that random-walks.
// At rest on level ground the accelerometer reads +g on z (specific force = a - g_vec).

#include <cstdint>

#include "core/geometry.hpp"
#include "sim/rng.hpp"
#include "sim/sim_params.hpp"

namespace morphnav::sim {

struct ImuSample {
  std::int64_t stamp_ns = 0;
  core::Vec3 accel = core::Vec3::Zero();  ///< specific force, m/s^2, body FLU
  core::Vec3 gyro = core::Vec3::Zero();   ///< rad/s, body FLU
};

/// Body motion the IMU senses (world = map ENU).
struct BodyKinematics {
  core::Quat orientation = core::Quat::Identity();        ///< body -> map
  core::Vec3 accel_world = core::Vec3::Zero();            ///< of the body origin, m/s^2
  core::Vec3 angular_velocity_body = core::Vec3::Zero();  ///< rad/s
};

class ImuSim {
 public:
  ImuSim(const ImuParams& params, double gravity, std::uint64_t seed);

  /// One sample; `dt` is the time since the previous one (advances the bias random walk).
  ImuSample sample(std::int64_t stamp_ns, double dt, const BodyKinematics& body);

  const core::Vec3& accelBias() const { return accel_bias_; }
  const core::Vec3& gyroBias() const { return gyro_bias_; }
  /// Per-sample white-noise standard deviations (density * sqrt(rate)).
  double accelSigma() const;
  double gyroSigma() const;
  const ImuParams& params() const { return params_; }

 private:
  const ImuParams params_;
  const double gravity_;
  Rng rng_;
  core::Vec3 accel_bias_, gyro_bias_;
};

}  // namespace morphnav::sim
