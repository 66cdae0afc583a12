#include "slam/imu_buffer.hpp"

#include <algorithm>
#include <cmath>

namespace morphnav::slam {

bool ImuBuffer::add(const ImuMeasurement& m) {
  if (!std::isfinite(m.stamp_s) || !m.accel.allFinite() || !m.gyro.allFinite()) return false;
  if (!samples_.empty() && m.stamp_s <= samples_.back().stamp_s) return false;
  samples_.push_back(m);
  while (samples_.front().stamp_s < m.stamp_s - keep_s_)
    samples_.pop_front();
  return true;
}

std::optional<core::Quat> ImuBuffer::rotationBetween(double t0, double t1) const {
  if (samples_.empty() || t1 < t0) return std::nullopt;
  // A sample stands for the rate over the interval it ends (as the simulator and most drivers
  // stamp them); coverage needs a sample at or before t0's interval and one at or after t1.
  if (samples_.front().stamp_s > t0 + 0.02 || samples_.back().stamp_s < t1 - 0.02) {
    return std::nullopt;
  }
  core::Quat q = core::Quat::Identity();
  double prev = t0;
  for (const auto& s : samples_) {
    if (s.stamp_s <= t0) continue;
    const double end = std::min(s.stamp_s, t1);
    const double dt = end - prev;
    if (dt > 0) {
      const core::Vec3 w = s.gyro * dt;
      const double a = w.norm();
      if (a > 1e-12) q = q * core::Quat(Eigen::AngleAxisd(a, w / a));
    }
    prev = end;
    if (s.stamp_s >= t1) break;
  }
  if (prev < t1) {  // the last sample ends before t1 (within the tolerance): extend it
    const core::Vec3 w = samples_.back().gyro * (t1 - prev);
    const double a = w.norm();
    if (a > 1e-12) q = q * core::Quat(Eigen::AngleAxisd(a, w / a));
  }
  return q.normalized();
}

std::optional<core::Vec3> ImuBuffer::upDirection(double t, double half_window, double gravity,
                                                 double tolerance) const {
  core::Vec3 sum = core::Vec3::Zero();
  int n = 0;
  for (const auto& s : samples_) {
    if (s.stamp_s < t - half_window || s.stamp_s > t + half_window) continue;
    sum += s.accel;
    ++n;
  }
  if (n < 5) return std::nullopt;
  const core::Vec3 mean = sum / n;
  if (std::abs(mean.norm() - gravity) > tolerance) return std::nullopt;
  for (const auto& s : samples_) {
    if (s.stamp_s < t - half_window || s.stamp_s > t + half_window) continue;
    if ((s.accel - mean).norm() > 2.0 * tolerance + 0.5) return std::nullopt;
  }
  return mean.normalized();
}

}  // namespace morphnav::slam
