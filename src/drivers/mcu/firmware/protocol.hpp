#pragma once
// MCU serial protocol v1 (docs/mcu-protocol.md): constants, message types and the decoded form
// of every message. Shared by the firmware and the host driver; freestanding C++ (no heap).

#include <stddef.h>
#include <stdint.h>

namespace morphnav::drivers::mcu {

inline constexpr uint8_t kProtocolVersion = 1;
inline constexpr int kWheels = 4;  ///< front-left, front-right, rear-left, rear-right
inline constexpr int kJoints = 8;

// Packet = version, type, seq, payload..., crc_lo, crc_hi; then COBS; then 0x00.
inline constexpr size_t kHeaderSize = 3;
inline constexpr size_t kCrcSize = 2;
inline constexpr size_t kMaxPayload = 64;
inline constexpr size_t kMaxPacket = kHeaderSize + kMaxPayload + kCrcSize;  // 69
inline constexpr size_t kMaxFrame = kMaxPacket + kMaxPacket / 254 + 1 + 1;  // + COBS + 0x00

// Scaling of the fixed-point fields.
inline constexpr double kWheelSpeedScale = 1e-3;  ///< int16 mrad/s -> rad/s
inline constexpr double kJointAngleScale = 1e-4;  ///< int16 0.1 mrad -> rad
inline constexpr double kVoltageScale = 1e-3;     ///< uint16 mV -> V
inline constexpr double kCurrentScale = 1e-2;     ///< int16 10 mA -> A

// Timing (milliseconds, MCU clock).
inline constexpr uint32_t kWheelWatchdogMs = 200;
inline constexpr uint32_t kStatusPeriodMs = 20;       ///< 50 Hz
inline constexpr uint32_t kHeartbeatPeriodMs = 1000;  ///< MCU -> host
inline constexpr uint32_t kHostSilentMs = 1000;       ///< no valid host frame -> fault bit
inline constexpr uint32_t kDefaultCountsPerRev = 4096;

enum class MsgType : uint8_t {
  // host -> MCU
  kWheelSpeeds = 0x01,
  kJointTargets = 0x02,
  kMorphCommand = 0x03,
  kHeartbeat = 0x04,  ///< both directions
  // MCU -> host
  kMorphAck = 0x81,
  kMorphDone = 0x82,
  kStatus = 0x83,
};

/// Configuration on the wire (matches robot::LocomotionMode for 0..2).
enum class Configuration : uint8_t { kUgv = 0, kUas = 1, kMip = 2, kUnknown = 0xFF };

enum class MorphState : uint8_t { kIdle = 0, kMorphing = 1, kFailed = 2 };

enum class MorphResult : uint8_t {
  kAccepted = 0,       ///< ack: started (or already there); done: completed
  kBusy = 1,           ///< ack: another morph is in progress
  kInvalidTarget = 2,  ///< ack: unknown or unsupported configuration
  kFault = 3,          ///< ack: refused because of a fault; done: did not finish in time
};

/// Fault bits in McuStatus::faults (low byte: protocol-defined; high byte: from the hardware).
namespace fault {
inline constexpr uint16_t kWheelWatchdog = 1u << 0;  ///< wheels stopped: no wheel command
inline constexpr uint16_t kHostSilent = 1u << 1;     ///< no valid frame from the host
inline constexpr uint16_t kMorphFailed = 1u << 2;    ///< last morph timed out
inline constexpr uint16_t kJointClamped = 1u << 3;   ///< a joint target was clamped to limits
inline constexpr uint16_t kRxErrors = 1u << 4;       ///< the MCU rejected frames since last status
inline constexpr uint16_t kHardwareMask = 0xFF00u;   ///< reported by McuHardware::faults()
}  // namespace fault

struct WheelSpeedsMsg {
  int16_t mrad_s[kWheels];
};
struct JointTargetsMsg {
  int16_t angle[kJoints];  ///< 0.1 mrad
};
struct MorphCommandMsg {
  uint8_t command_id;
  Configuration target;
};
struct HeartbeatMsg {
  uint32_t time_ms;
};
struct MorphAckMsg {
  uint8_t command_id;
  MorphResult result;
};
struct MorphDoneMsg {
  uint8_t command_id;
  MorphResult result;
  Configuration configuration;
};
struct StatusMsg {
  uint32_t time_ms;
  int16_t joint_angle[kJoints];  ///< 0.1 mrad
  int32_t encoder[kWheels];      ///< counts, wrap around
  uint16_t battery_mv;
  int16_t battery_current;  ///< 10 mA, positive = discharging
  uint16_t faults;
  Configuration configuration;
  MorphState morph_state;
  uint8_t morph_command_id;  ///< last morph command id seen
  uint16_t rx_errors;        ///< frames the MCU rejected since boot (wraps)
};

/// Payload sizes of v1. Receivers accept longer payloads (fields appended by a later minor
/// revision) and ignore the tail; shorter ones are rejected.
inline constexpr size_t kWheelSpeedsSize = 8;
inline constexpr size_t kJointTargetsSize = 16;
inline constexpr size_t kMorphCommandSize = 2;
inline constexpr size_t kHeartbeatSize = 4;
inline constexpr size_t kMorphAckSize = 2;
inline constexpr size_t kMorphDoneSize = 3;
inline constexpr size_t kStatusSize = 47;

}  // namespace morphnav::drivers::mcu
