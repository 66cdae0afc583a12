#include "core/frames.hpp"

namespace morphnav::core {
namespace {

// Maps ENU vectors to NED: swap x/y, negate z (a proper rotation, det = +1).
const Eigen::Matrix3d& nedFromEnu() {
  static const Eigen::Matrix3d m = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  return m;
}
// Maps FRD body vectors to FLU: rotation by pi about x.
const Eigen::Matrix3d& fluFromFrd() {
  static const Eigen::Matrix3d m = (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  return m;
}

}  // namespace

Quat orientationEnuFluToNedFrd(const Quat& q_enu_flu) {
  return Quat(nedFromEnu() * q_enu_flu.normalized().toRotationMatrix() * fluFromFrd()).normalized();
}

Quat orientationNedFrdToEnuFlu(const Quat& q_ned_frd) {
  // Both fixed matrices are their own inverses.
  return Quat(nedFromEnu() * q_ned_frd.normalized().toRotationMatrix() * fluFromFrd()).normalized();
}

}  // namespace morphnav::core
