#include "sim/sim_events.hpp"

namespace morphnav::sim {

const char* eventTypeName(SimEventType type) {
  switch (type) {
    case SimEventType::kCollision:
      return "collision";
    case SimEventType::kFall:
      return "fall";
    case SimEventType::kHardLanding:
      return "hard_landing";
    case SimEventType::kTookOff:
      return "took_off";
    case SimEventType::kLanded:
      return "landed";
    case SimEventType::kMorphStarted:
      return "morph_started";
    case SimEventType::kMorphCompleted:
      return "morph_completed";
    case SimEventType::kMorphRefused:
      return "morph_refused";
    case SimEventType::kBatteryDepleted:
      return "battery_depleted";
    case SimEventType::kBrownout:
      return "brownout";
  }
  return "?";
}

bool isFailure(SimEventType type) {
  return type == SimEventType::kCollision || type == SimEventType::kFall ||
         type == SimEventType::kHardLanding || type == SimEventType::kBatteryDepleted;
}

}  // namespace morphnav::sim
