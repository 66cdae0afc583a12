#pragma once
// What the simulated flight controller needs from the vehicle it flies. The FC implements
// ArduCopter's guided-mode rules (modes, arming checks, acks, landed state); the airframe only
// moves. Implemented by VehicleAirframe (the simulator's sim::Vehicle) and by test doubles.
// All quantities are ENU / FLU (the FC converts to NED at its MAVLink side).

#include <optional>

#include "core/geometry.hpp"

namespace morphnav::sim::fc {

struct AirframeState {
  core::Vec3 position = core::Vec3::Zero();         ///< ENU, m
  core::Vec3 velocity = core::Vec3::Zero();         ///< ENU, m/s
  core::Quat orientation = core::Quat::Identity();  ///< body FLU in ENU
  core::Vec3 body_rates = core::Vec3::Zero();       ///< FLU, rad/s
  bool landed = true;                               ///< resting on a surface
  bool armed = false;                               ///< motors armed
};

struct AirframeBattery {
  double voltage_v = 0.0;
  double current_a = 0.0;
  double consumed_mah = 0.0;
  int remaining_pct = -1;  ///< -1 unknown
};

class Airframe {
 public:
  virtual ~Airframe() = default;
  virtual AirframeState state() const = 0;
  /// True when the robot is in its flying (UAS) configuration; arming is refused otherwise.
  virtual bool uasConfiguration() const = 0;
  /// Motor hooks; false = the airframe refused (e.g. not landed).
  virtual bool armMotors() = 0;
  virtual bool disarmMotors() = 0;
  /// Climb vertically to `altitude_m` above the take-off point, then hold.
  virtual bool takeoff(double altitude_m) = 0;
  /// Descend at the current horizontal position until touchdown.
  virtual bool land() = 0;
  /// Fly to `position` (ENU) and hold, with an optional heading (ENU yaw).
  virtual void setPositionTarget(const core::Vec3& position, std::optional<double> yaw) = 0;
  /// A target with velocity and acceleration feed-forward, moving on with them until the next
  /// (ModeGuided pos-vel-accel). Airframes without feed-forward take the position alone.
  virtual void setTrajectoryTarget(const core::Vec3& position, const core::Vec3& velocity,
                                   const core::Vec3& acceleration, std::optional<double> yaw) {
    (void)velocity, (void)acceleration;
    setPositionTarget(position, yaw);
  }
  virtual AirframeBattery battery() const = 0;
};

}  // namespace morphnav::sim::fc
