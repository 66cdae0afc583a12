#include "drivers/mavlink/enums.hpp"

#include <array>
#include <string_view>

namespace morphnav::drivers::mavlink {

std::string mavResultName(std::uint8_t result) {
  static constexpr std::array<std::string_view, 11> kNames = {
      "MAV_RESULT_ACCEPTED",         "MAV_RESULT_TEMPORARILY_REJECTED",
      "MAV_RESULT_DENIED",           "MAV_RESULT_UNSUPPORTED",
      "MAV_RESULT_FAILED",           "MAV_RESULT_IN_PROGRESS",
      "MAV_RESULT_CANCELLED",        "MAV_RESULT_COMMAND_LONG_ONLY",
      "MAV_RESULT_COMMAND_INT_ONLY", "MAV_RESULT_UNSUPPORTED_MAV_FRAME",
      "MAV_RESULT_NOT_IN_CONTROL"};
  if (result < kNames.size()) return std::string(kNames[result]);
  return "MAV_RESULT_" + std::to_string(result);
}

namespace {
constexpr std::array<std::string_view, 29> kCopterModes = {
    "STABILIZE", "ACRO",     "ALT_HOLD", "AUTO",   "GUIDED",   "LOITER",     "RTL",
    "CIRCLE",    "",         "LAND",     "",       "DRIFT",    "",           "SPORT",
    "FLIP",      "AUTOTUNE", "POSHOLD",  "BRAKE",  "THROW",    "AVOID_ADSB", "GUIDED_NOGPS",
    "SMART_RTL", "FLOWHOLD", "FOLLOW",   "ZIGZAG", "SYSTEMID", "AUTOROTATE", "AUTO_RTL",
    "TURTLE"};
}  // namespace

bool isCopterMode(std::uint32_t custom_mode) {
  return custom_mode < kCopterModes.size() && !kCopterModes[custom_mode].empty();
}

std::string copterModeName(std::uint32_t custom_mode) {
  if (isCopterMode(custom_mode)) return std::string(kCopterModes[custom_mode]);
  return "MODE_" + std::to_string(custom_mode);
}

}  // namespace morphnav::drivers::mavlink
