#include "sim/imu_sim.hpp"

#include <cmath>

namespace morphnav::sim {

using core::Vec3;

namespace {
Vec3 gaussianVec(Rng& rng, double sigma) {
  const double x = rng.gaussian(sigma);
  const double y = rng.gaussian(sigma);
  return {x, y, rng.gaussian(sigma)};
}
}  // namespace

ImuSim::ImuSim(const ImuParams& params, double gravity, std::uint64_t seed)
    : params_(params), gravity_(gravity), rng_(makeRng(seed, RngStream::kImu)) {
  accel_bias_ = gaussianVec(rng_, params_.accel_bias_initial_sigma);
  gyro_bias_ = gaussianVec(rng_, params_.gyro_bias_initial_sigma);
}

double ImuSim::accelSigma() const {
  return params_.accel_noise_density * std::sqrt(params_.rate_hz);
}
double ImuSim::gyroSigma() const {
  return params_.gyro_noise_density * std::sqrt(params_.rate_hz);
}

ImuSample ImuSim::sample(std::int64_t stamp_ns, double dt, const BodyKinematics& body) {
  if (dt > 0.0) {
    accel_bias_ += gaussianVec(rng_, params_.accel_bias_walk * std::sqrt(dt));
    gyro_bias_ += gaussianVec(rng_, params_.gyro_bias_walk * std::sqrt(dt));
  }
  const Vec3& w = body.angular_velocity_body;
  const Vec3& r = params_.mount_offset;
  // Specific force at the mount: body acceleration minus gravity, plus the centripetal term.
  const Vec3 f_body = body.orientation.conjugate() * (body.accel_world + Vec3(0, 0, gravity_)) +
                      w.cross(w.cross(r));
  ImuSample s;
  s.stamp_ns = stamp_ns;
  s.accel = f_body + accel_bias_ + gaussianVec(rng_, accelSigma());
  s.gyro = w + gyro_bias_ + gaussianVec(rng_, gyroSigma());
  return s;
}

}  // namespace morphnav::sim
