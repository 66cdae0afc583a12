#pragma once
// Physical constants and unit conversions. SI everywhere (m, s, rad, W, J, kg).

namespace morphnav::core {

inline constexpr double kGravity = 9.80665;           // m/s^2, standard gravity
inline constexpr double kAirDensitySeaLevel = 1.225;  // kg/m^3, ISA sea level, 15 degC
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kHalfPi = kPi / 2.0;
inline constexpr double kJoulesPerWattHour = 3600.0;

constexpr double degToRad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double radToDeg(double rad) {
  return rad * 180.0 / kPi;
}

}  // namespace morphnav::core
