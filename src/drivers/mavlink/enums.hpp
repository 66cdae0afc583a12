#pragma once
// Enum values used by the link (common.xml, ardupilotmega.xml) and their names.

#include <cstdint>
#include <string>

namespace morphnav::drivers::mavlink {

namespace mav_cmd {
constexpr std::uint16_t kNavLand = 21;
constexpr std::uint16_t kNavTakeoff = 22;
constexpr std::uint16_t kDoSetMode = 176;
constexpr std::uint16_t kComponentArmDisarm = 400;
constexpr std::uint16_t kSetMessageInterval = 511;
constexpr std::uint16_t kRequestMessage = 512;
}  // namespace mav_cmd

enum class MavResult : std::uint8_t {
  kAccepted = 0,
  kTemporarilyRejected = 1,
  kDenied = 2,
  kUnsupported = 3,
  kFailed = 4,
  kInProgress = 5,
  kCancelled = 6,
  kCommandLongOnly = 7,
  kCommandIntOnly = 8,
  kUnsupportedMavFrame = 9,
  kNotInControl = 10,
};
/// "MAV_RESULT_DENIED", ...; "MAV_RESULT_<n>" for values we do not know.
std::string mavResultName(std::uint8_t result);

namespace copter_mode {
constexpr std::uint32_t kStabilize = 0;
constexpr std::uint32_t kGuided = 4;
constexpr std::uint32_t kLand = 9;
}  // namespace copter_mode
/// ArduCopter mode name for HEARTBEAT.custom_mode ("GUIDED", "LAND", "MODE_<n>" if unknown).
std::string copterModeName(std::uint32_t custom_mode);
/// True for a custom_mode number ArduCopter has.
bool isCopterMode(std::uint32_t custom_mode);

namespace mode_flag {
constexpr std::uint8_t kCustomModeEnabled = 1;
constexpr std::uint8_t kGuidedEnabled = 8;
constexpr std::uint8_t kStabilizeEnabled = 16;
constexpr std::uint8_t kSafetyArmed = 128;
}  // namespace mode_flag

namespace mav_type {
constexpr std::uint8_t kQuadrotor = 2;
constexpr std::uint8_t kGcs = 6;
constexpr std::uint8_t kOnboardController = 18;
}  // namespace mav_type
namespace mav_autopilot {
constexpr std::uint8_t kArdupilotMega = 3;
constexpr std::uint8_t kInvalid = 8;
}  // namespace mav_autopilot
namespace mav_state {
constexpr std::uint8_t kStandby = 3;
constexpr std::uint8_t kActive = 4;
}  // namespace mav_state
namespace mav_comp {
constexpr std::uint8_t kAutopilot1 = 1;
constexpr std::uint8_t kOnboardComputer = 191;
constexpr std::uint8_t kVisualInertialOdometry = 197;
}  // namespace mav_comp

enum class MavLandedState : std::uint8_t {
  kUndefined = 0,
  kOnGround = 1,
  kInAir = 2,
  kTakeoff = 3,
  kLanding = 4
};

namespace mav_frame {
constexpr std::uint8_t kLocalNed = 1;
constexpr std::uint8_t kBodyFrd = 12;
constexpr std::uint8_t kLocalFrd = 20;
}  // namespace mav_frame

namespace type_mask {
constexpr std::uint16_t kPositionOnly = 3576;    // 0x0DF8: ignore vel, acc, yaw, yaw_rate
constexpr std::uint16_t kPositionAndYaw = 2552;  // 0x09F8: as above but use yaw
constexpr std::uint16_t kIgnoreYaw = 1024;
constexpr std::uint16_t kIgnorePosition = 0x7, kIgnoreVelocity = 0x38, kIgnoreAccel = 0x1C0;
constexpr std::uint16_t kForce = 512;  // afx..afz are a force, not an acceleration
constexpr std::uint16_t kIgnoreYawRate = 2048;
/// Position, velocity and acceleration used, yaw and yaw rate ignored: 0x0C00.
constexpr std::uint16_t kPosVelAccel = kIgnoreYaw | kIgnoreYawRate;
constexpr std::uint16_t kPosVelAccelYaw = kIgnoreYawRate;  // 0x0800
}  // namespace type_mask

namespace ekf_flag {  // EKF_STATUS_FLAGS (ardupilotmega.xml)
constexpr std::uint16_t kAttitude = 1;
constexpr std::uint16_t kVelocityHoriz = 2;
constexpr std::uint16_t kVelocityVert = 4;
constexpr std::uint16_t kPosHorizRel = 8;
constexpr std::uint16_t kPosHorizAbs = 16;
constexpr std::uint16_t kPosVertAbs = 32;
constexpr std::uint16_t kPosVertAgl = 64;
constexpr std::uint16_t kConstPosMode = 128;
constexpr std::uint16_t kPredPosHorizRel = 256;
constexpr std::uint16_t kPredPosHorizAbs = 512;
}  // namespace ekf_flag

namespace mav_severity {
constexpr std::uint8_t kCritical = 2;
constexpr std::uint8_t kWarning = 4;
constexpr std::uint8_t kInfo = 6;
}  // namespace mav_severity

}  // namespace morphnav::drivers::mavlink
