#pragma once
// IMU samples for the front end: the gyro's rotation between two frames (the tracker's rotation
// prior) and the accelerometer's "up" direction where the body is not accelerating (the pose
// graph's roll/pitch constraint).

#include <deque>
#include <optional>

#include "core/geometry.hpp"
#include "slam/slam_types.hpp"

namespace morphnav::slam {

class ImuBuffer {
 public:
  /// Samples must come in time order; older ones than `keep_s` behind the newest are dropped.
  explicit ImuBuffer(double keep_s = 5.0) : keep_s_(keep_s) {}
  /// Returns false (sample ignored) for a non-finite or out-of-order sample.
  bool add(const ImuMeasurement& m);
  bool empty() const { return samples_.empty(); }
  /// Body rotation from t0 to t1 (R_b0_b1) by integrating the gyro; nullopt when the samples do
  /// not cover [t0, t1].
  std::optional<core::Quat> rotationBetween(double t0, double t1) const;
  /// Mean specific-force direction (unit, body frame) over [t - half_window, t + half_window]
  /// when the body is nearly unaccelerated there: |mean| within `tolerance` of `gravity` and no
  /// sample further than 2 * tolerance from the mean. nullopt otherwise.
  std::optional<core::Vec3> upDirection(double t, double half_window, double gravity = 9.80665,
                                        double tolerance = 0.25) const;

 private:
  double keep_s_;
  std::deque<ImuMeasurement> samples_;
};

}  // namespace morphnav::slam
