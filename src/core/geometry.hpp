#pragma once
// Geometry types on Eigen. World frame `map` is ENU (x east/forward, y north/left, z up),
// body frame FLU, as in REP-103/105.

#include <Eigen/Geometry>

namespace morphnav::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

/// Wraps an angle to (-pi, pi].
double wrapAngle(double angle);

/// Signed smallest difference a - b, wrapped to (-pi, pi].
double angleDiff(double a, double b);

/// Rotation about +z by `yaw` (rad).
Quat quatFromYaw(double yaw);

/// Roll-pitch-yaw (intrinsic Z-Y'-X'', as in ROS tf2) to a quaternion.
Quat quatFromRpy(double roll, double pitch, double yaw);

/// Yaw (heading about +z) of a rotation, in (-pi, pi].
double yawOf(const Quat& q);

/// Roll, pitch, yaw of a rotation (inverse of quatFromRpy away from pitch = +-pi/2).
Vec3 rpyOf(const Quat& q);

/// Euclidean distance from p to the segment a-b (to a when a == b).
double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b);

/// A rigid 3D pose: position in the parent frame and orientation of the child frame.
struct Pose3 {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();

  static Pose3 fromXyzYaw(double x, double y, double z, double yaw) {
    return {Vec3(x, y, z), quatFromYaw(yaw)};
  }
  double yaw() const { return yawOf(orientation); }
  Eigen::Isometry3d isometry() const;
  static Pose3 fromIsometry(const Eigen::Isometry3d& iso);
  /// Composition: (*this) * other, i.e. `other` expressed in this pose's parent frame.
  Pose3 operator*(const Pose3& other) const;
  Pose3 inverse() const;
  /// Maps a point given in this pose's child frame to the parent frame.
  Vec3 transform(const Vec3& p_child) const { return position + orientation * p_child; }
};

/// A planar pose on the driving plane (x, y, heading).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Vec2 xy() const { return {x, y}; }
};

/// Axis-aligned box given by its minimum and maximum corners.
struct Aabb {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Vec3 size() const { return max - min; }
  Vec3 center() const { return 0.5 * (min + max); }
};

}  // namespace morphnav::core
