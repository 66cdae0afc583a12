#pragma once
// ENU <-> NED conversions. morphnav works in ENU (`map`, REP-103); MAVLink's LOCAL_NED is
// converted at the driver boundary only, with exactly these functions:
//   x_ned = y_enu, y_ned = x_enu, z_ned = -z_enu, yaw_ned = pi/2 - yaw_enu.

#include "core/geometry.hpp"
#include "core/units.hpp"

namespace morphnav::core {

/// Position or velocity vector ENU -> NED (the map is an involution: also NED -> ENU).
inline Vec3 enuToNed(const Vec3& v) {
  return {v.y(), v.x(), -v.z()};
}
inline Vec3 nedToEnu(const Vec3& v) {
  return {v.y(), v.x(), -v.z()};
}

/// Heading ENU (counter-clockwise from east) -> NED (clockwise from north), wrapped to (-pi, pi].
inline double yawEnuToNed(double yaw_enu) {
  return wrapAngle(kHalfPi - yaw_enu);
}
inline double yawNedToEnu(double yaw_ned) {
  return wrapAngle(kHalfPi - yaw_ned);
}

/// Body orientation (FLU body in ENU) -> (FRD body in NED), and back. Both frames change:
/// q_ned_frd = q_ned_enu * q_enu_flu * q_flu_frd.
Quat orientationEnuFluToNedFrd(const Quat& q_enu_flu);
Quat orientationNedFrdToEnuFlu(const Quat& q_ned_frd);

}  // namespace morphnav::core
