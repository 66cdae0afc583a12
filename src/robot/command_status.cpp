#include "robot/command_status.hpp"

namespace morphnav::robot {

const char* commandStateName(CommandState s) {
  switch (s) {
    case CommandState::kPending:
      return "pending";
    case CommandState::kAccepted:
      return "accepted";
    case CommandState::kRejected:
      return "rejected";
    case CommandState::kTimedOut:
      return "timed_out";
    case CommandState::kUnknown:
      return "unknown";
  }
  return "unknown";
}

}  // namespace morphnav::robot
