#pragma once
// Events the simulator reports. Collisions, falls, hard landings and an empty battery are
// failures: a run that saw one must not be reported as a success.

#include <cstdint>
#include <string>

#include "core/geometry.hpp"

namespace morphnav::sim {

enum class SimEventType {
  kCollision,    ///< the current box (UGV / UAS / in between) intersects the world
  kFall,         ///< drove off an edge (surface dropped by more than max_step_drop_m)
  kHardLanding,  ///< touched a surface faster than hard_landing_speed_mps
  kTookOff,
  kLanded,
  kMorphStarted,
  kMorphCompleted,
  kMorphRefused,
  kBatteryDepleted,
  kBrownout,  ///< a load asked for more power than the pack can deliver
};

const char* eventTypeName(SimEventType type);
bool isFailure(SimEventType type);

struct SimEvent {
  SimEventType type;
  std::int64_t stamp_ns = 0;
  core::Vec3 position = core::Vec3::Zero();  ///< vehicle pose origin when it happened
  std::string text;
};

}  // namespace morphnav::sim
