#pragma once
// The executive's view of the flight controller (ArduCopter in guided mode).
// Implemented by the MAVLink client (drivers/mavlink); the simulator serves the same MAVLink
// bytes, so the executive never knows which one it talks to. All positions are ENU (`map`);
// conversion to LOCAL_NED happens inside the implementation only.

#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "robot/command_status.hpp"

namespace morphnav::robot {

enum class LandedState { kUnknown, kOnGround, kInAir, kTakeoff, kLanding };

struct FlightState {
  bool connected = false;  ///< an autopilot heartbeat arrived within the link timeout
  bool armed = false;
  std::uint32_t custom_mode = 0;  ///< ArduCopter mode number (GUIDED 4, LAND 9, ...)
  std::string mode_name;          ///< e.g. "GUIDED"
  LandedState landed = LandedState::kUnknown;
  std::optional<core::Vec3> position;  ///< ENU, from LOCAL_POSITION_NED
  core::Vec3 velocity = core::Vec3::Zero();
  std::optional<double> yaw;  ///< ENU, from ATTITUDE
  double battery_voltage = 0.0;
  int battery_remaining_pct = -1;  ///< -1 unknown
  double last_heartbeat_s = -1.0;  ///< clock time of the last autopilot heartbeat
};

enum class FlightEventType {
  kLinkLost,
  kLinkRestored,
  kModeChanged,
  kArmed,
  kDisarmed,
  kStatusText
};

struct GuidedSetpoint {
  core::Vec3 position = core::Vec3::Zero();      ///< ENU, m
  core::Vec3 velocity = core::Vec3::Zero();      ///< ENU, m/s
  core::Vec3 acceleration = core::Vec3::Zero();  ///< ENU, m/s^2
  std::optional<double> yaw;                     ///< ENU, rad
};

struct FlightEvent {
  FlightEventType type;
  double time_s = 0.0;
  std::string text;
};

class FlightController {
 public:
  virtual ~FlightController() = default;

  /// Reads incoming data, sends periodic messages, advances command timeouts. Call every cycle.
  virtual void update() = 0;
  virtual const FlightState& state() const = 0;
  /// Events since the last call (link lost, mode changes, ...).
  virtual std::vector<FlightEvent> takeEvents() = 0;

  // Asynchronous commands; each waits for its acknowledgement with timeout and bounded retries.
  virtual CommandTicket setGuided() = 0;
  virtual CommandTicket setLandMode() = 0;
  virtual CommandTicket arm() = 0;
  virtual CommandTicket disarm() = 0;
  virtual CommandTicket takeoff(double altitude_m) = 0;
  virtual CommandTicket land() = 0;
  virtual CommandStatus commandStatus(CommandTicket ticket) const = 0;

  /// Position target (ENU) with optional yaw (ENU); a set-point, not acknowledged.
  virtual void goTo(const core::Vec3& position, std::optional<double> yaw) = 0;
  /// Position target with velocity and acceleration feed-forward (ENU), for a time-parameterised
  /// trajectory streamed at >= 10 Hz; the autopilot moves the target on with them between
  /// set-points. Not acknowledged.
  virtual void followSetpoint(const GuidedSetpoint& setpoint) = 0;
  /// External-navigation pose for the EKF (SLAM output), ENU body FLU.
  virtual void sendVisionPose(const core::Pose3& pose, double stamp_s) = 0;
};

}  // namespace morphnav::robot
