#pragma once
// SI <-> wire fixed point (protocol.hpp scales), saturating; NaN maps to 0 so that a bad
// set-point can never become a full-speed command.

#include <cmath>
#include <cstdint>
#include <limits>

#include "drivers/mcu/firmware/protocol.hpp"

namespace morphnav::drivers::mcu {

inline std::int16_t toFixed16(double value, double scale) {
  if (std::isnan(value)) return 0;
  const double v = std::round(value / scale);
  if (v >= std::numeric_limits<std::int16_t>::max())
    return std::numeric_limits<std::int16_t>::max();
  if (v <= std::numeric_limits<std::int16_t>::min())
    return std::numeric_limits<std::int16_t>::min();
  return static_cast<std::int16_t>(v);
}

inline double fromFixed(double fixed, double scale) {
  return fixed * scale;
}

}  // namespace morphnav::drivers::mcu
