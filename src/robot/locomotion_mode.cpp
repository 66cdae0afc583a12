#include "robot/locomotion_mode.hpp"

namespace morphnav::robot {

std::string_view configurationName(LocomotionMode mode) {
  switch (mode) {
    case LocomotionMode::kGround:
      return "ugv";
    case LocomotionMode::kAir:
      return "uas";
    case LocomotionMode::kMip:
      return "mip";
  }
  return "unknown";
}

std::string_view modeWord(LocomotionMode mode) {
  switch (mode) {
    case LocomotionMode::kGround:
      return "ground";
    case LocomotionMode::kAir:
      return "air";
    case LocomotionMode::kMip:
      return "mip";
  }
  return "unknown";
}

std::optional<LocomotionMode> parseLocomotionMode(std::string_view text) {
  if (text == "ugv" || text == "ground") return LocomotionMode::kGround;
  if (text == "uas" || text == "air") return LocomotionMode::kAir;
  if (text == "mip") return LocomotionMode::kMip;
  return std::nullopt;
}

}  // namespace morphnav::robot
