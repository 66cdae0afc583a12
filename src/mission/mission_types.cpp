#include "mission/mission_types.hpp"

namespace morphnav::mission {

std::string_view stateName(State s) {
  switch (s) {
    case State::kIdle:
      return "idle";
    case State::kPlanning:
      return "planning";
    case State::kDriving:
      return "driving";
    case State::kMorphingToUas:
      return "morphing_to_uas";
    case State::kArming:
      return "arming";
    case State::kTakingOff:
      return "taking_off";
    case State::kFlying:
      return "flying";
    case State::kLanding:
      return "landing";
    case State::kDisarming:
      return "disarming";
    case State::kMorphingToUgv:
      return "morphing_to_ugv";
    case State::kHolding:
      return "holding";
    case State::kDone:
      return "done";
    case State::kAborted:
      return "aborted";
  }
  return "?";
}

std::string_view policyName(Policy p) {
  return p == Policy::kGroundFirst ? "ground-first" : "energy-optimal";
}

std::optional<Policy> parsePolicy(std::string_view text) {
  if (text == "ground-first") return Policy::kGroundFirst;
  if (text == "energy-optimal") return Policy::kEnergyOptimal;
  return std::nullopt;
}

std::string_view flightFollowerName(FlightFollower f) {
  return f == FlightFollower::kTrajectory ? "trajectory" : "carrot";
}

std::optional<FlightFollower> parseFlightFollower(std::string_view text) {
  if (text == "trajectory") return FlightFollower::kTrajectory;
  if (text == "carrot") return FlightFollower::kCarrot;
  return std::nullopt;
}

}  // namespace morphnav::mission
