#include "core/geometry.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace morphnav::core {

double wrapAngle(double angle) {
  double a = std::fmod(angle + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

double angleDiff(double a, double b) {
  return wrapAngle(a - b);
}

Quat quatFromYaw(double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
}

Quat quatFromRpy(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

double yawOf(const Quat& q) {
  // Same formula as tf2::getYaw: robust near pitch = +-pi/2 and for non-unit input.
  const double siny_cosp = 2.0 * (q.w() * q.z() + q.x() * q.y());
  const double cosy_cosp = 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z());
  return std::atan2(siny_cosp, cosy_cosp);
}

Vec3 rpyOf(const Quat& q) {
  const double sinr_cosp = 2.0 * (q.w() * q.x() + q.y() * q.z());
  const double cosr_cosp = 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y());
  const double sinp = 2.0 * (q.w() * q.y() - q.z() * q.x());
  const double pitch = std::abs(sinp) >= 1.0 ? std::copysign(kPi / 2.0, sinp) : std::asin(sinp);
  return {std::atan2(sinr_cosp, cosr_cosp), pitch, yawOf(q)};
}

Eigen::Isometry3d Pose3::isometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = orientation.normalized().toRotationMatrix();
  iso.translation() = position;
  return iso;
}

Pose3 Pose3::fromIsometry(const Eigen::Isometry3d& iso) {
  return {iso.translation(), Quat(iso.rotation()).normalized()};
}

Pose3 Pose3::operator*(const Pose3& other) const {
  return {position + orientation * other.position, (orientation * other.orientation).normalized()};
}

Pose3 Pose3::inverse() const {
  const Quat inv = orientation.conjugate();
  return {-(inv * position), inv};
}

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double u = l2 > 1e-18 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

}  // namespace morphnav::core
