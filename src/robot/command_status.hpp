#pragma once
// Outcome of an asynchronous command to hardware (flight controller or MCU).

#include <cstdint>
#include <string>

namespace morphnav::robot {

enum class CommandState {
  kPending,   ///< sent, waiting for acknowledgement / completion
  kAccepted,  ///< acknowledged as accepted (for morphs: completed)
  kRejected,  ///< the device refused it; `detail` says why (e.g. the MAV_RESULT name)
  kTimedOut,  ///< no answer after the configured timeout and retries
  kUnknown,   ///< no such command ticket
};

/// Ticket returned by asynchronous commands; poll its state on the interface that issued it.
using CommandTicket = std::uint32_t;

struct CommandStatus {
  CommandState state = CommandState::kUnknown;
  std::string detail;
  bool done() const { return state != CommandState::kPending; }
  bool ok() const { return state == CommandState::kAccepted; }
};

const char* commandStateName(CommandState s);

}  // namespace morphnav::robot
