#pragma once
// Locomotion modes of a ground-aerial morphing robot (the M4 of the paper).

#include <optional>
#include <string_view>

namespace morphnav::robot {

enum class LocomotionMode {
  kGround,  ///< UGV: driving on the wheels (the shrouded propellers)
  kAir,     ///< UAS: flying as a quadrotor
  kMip,     ///< mobile inverted pendulum; reserved, no planner or controller uses it yet
};

/// Configuration name used in profiles and logs: "ugv", "uas", "mip".
std::string_view configurationName(LocomotionMode mode);
/// Word used in plans and JSON output: "ground", "air", "mip".
std::string_view modeWord(LocomotionMode mode);
/// Accepts both spellings ("ugv"/"ground", "uas"/"air", "mip").
std::optional<LocomotionMode> parseLocomotionMode(std::string_view text);

}  // namespace morphnav::robot
