#pragma once
// Multirotor in guided mode, shaped after ArduCopter's position controller (AC_PosControl):
// position error -> sqrt controller -> velocity demand (speed / climb / descent limits) ->
// PI velocity loop -> acceleration demand (accel, lean limits) -> jerk limit -> first-order
// attitude / thrust lag -> rigid-body dynamics with drag and optional wind.
//
// Two delays reproduce the paper's observation (~1 s between command and motion, altitude and
// heading oscillation with overshoot): commands (targets, take-off, land) take effect after
// `command_latency_s`, and the controller acts on a state estimate `feedback_delay_s` old
// (the vision pose reaching the EKF late).

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "robot/robot_profile.hpp"
#include "sim/rng.hpp"
#include "sim/sim_params.hpp"

namespace morphnav::sim {

enum class FlightPhase { kDisarmed, kArmedLanded, kTakingOff, kFlying, kLanding };
const char* flightPhaseName(FlightPhase phase);

struct AirEvent {
  enum class Type { kTookOff, kLanded, kHardLanding } type;
  double vertical_speed = 0.0;  ///< at touchdown, m/s (negative down)
};

class AirVehicle {
 public:
  AirVehicle(const robot::RobotProfile& profile, const AirSimParams& params, double step_s,
             std::uint64_t seed);

  /// Places the vehicle at rest on a surface, disarmed; clears queued commands.
  void reset(const core::Vec3& position, double yaw);

  // Commands. Arming is immediate (as ArduCopter); the rest take effect after the latency.
  bool arm();                       ///< only when landed
  bool disarm(bool force = false);  ///< only when landed unless forced (crash: motors cut)
  bool takeoff(double altitude_above_surface);  ///< only when armed and landed
  bool land();                                  ///< only when airborne
  void setPositionTarget(const core::Vec3& position, std::optional<double> yaw);
  /// A guided target with velocity and acceleration feed-forward (ArduCopter's
  /// SET_POSITION_TARGET_LOCAL_NED with position, velocity and acceleration): the target moves on
  /// with them (p += v dt + a dt^2 / 2, v += a dt) until the next one, and stops (velocity and
  /// acceleration zeroed, position held) guided_timeout_s after the last, as ArduCopter's
  /// GUID_TIMEOUT.
  void setTrajectoryTarget(const core::Vec3& position, const core::Vec3& velocity,
                           const core::Vec3& acceleration, std::optional<double> yaw);

  /// Advances by dt; `surface_z` is world.surfaceHeightAt() under the vehicle.
  void step(double dt, double surface_z);
  /// After a collision: stop dead where the vehicle was before the step.
  void blockAt(const core::Vec3& position);

  FlightPhase phase() const { return phase_; }
  bool armed() const { return phase_ != FlightPhase::kDisarmed; }
  /// Resting on a surface and not flying (a vehicle disarmed in the air is falling, not landed).
  bool landed() const {
    return on_surface_ && (phase_ == FlightPhase::kDisarmed || phase_ == FlightPhase::kArmedLanded);
  }
  const core::Vec3& position() const { return p_; }
  const core::Vec3& velocity() const { return v_; }
  double yaw() const { return yaw_; }
  double yawRate() const { return yaw_rate_; }
  /// Orientation: yaw, then the tilt that points the thrust along the rotor acceleration.
  core::Quat orientation() const;
  /// Total rotor thrust, N.
  double thrustN() const { return thrust_n_; }
  /// The target the controller is tracking now (after the latency), if any.
  std::optional<core::Vec3> activeTarget() const;
  std::size_t pendingCommands() const { return queue_.size(); }
  std::vector<AirEvent> takeEvents();

 private:
  enum class CmdKind { kTarget, kTakeoff, kLand };
  struct Command {
    CmdKind kind;
    std::int64_t due_ns;
    core::Vec3 position;
    std::optional<double> yaw;
    double altitude;
    core::Vec3 velocity = core::Vec3::Zero(), acceleration = core::Vec3::Zero();
  };
  struct Estimate {
    core::Vec3 p, v;
    double yaw;
  };
  void apply(const Command& c, double surface_z);
  void advanceTarget(double dt);
  void shapeReference(double dt, double surface_z);
  void control(double dt, double surface_z, const Estimate& est);
  void contact(double dt, double surface_z);
  core::Vec3 wind(double dt);

  const robot::RobotProfile profile_;
  const AirSimParams params_;
  const std::int64_t latency_ns_;
  const std::size_t delay_steps_;
  const std::size_t vel_delay_steps_;
  std::int64_t now_ns_ = 0;
  FlightPhase phase_ = FlightPhase::kDisarmed;
  core::Vec3 p_ = core::Vec3::Zero(), v_ = core::Vec3::Zero();
  core::Vec3 a_rotor_ = core::Vec3::Zero();  // acceleration the rotors produce (excl. gravity)
  core::Vec3 a_cmd_ = core::Vec3::Zero();    // controller demand
  core::Vec3 ref_p_ = core::Vec3::Zero(), ref_v_ = core::Vec3::Zero(), ref_a_ = core::Vec3::Zero();
  core::Vec3 vel_integral_ = core::Vec3::Zero();
  double yaw_ = 0.0, yaw_rate_ = 0.0, yaw_rate_cmd_ = 0.0;
  core::Vec3 target_ = core::Vec3::Zero();
  core::Vec3 target_v_ = core::Vec3::Zero(), target_a_ = core::Vec3::Zero();  // feed-forward
  std::int64_t target_since_ns_ = 0;
  double target_yaw_ = 0.0;
  bool has_target_ = false;
  double touch_time_ = 0.0;
  bool on_surface_ = true;
  double thrust_n_ = 0.0;
  core::Vec3 gust_ = core::Vec3::Zero();
  std::deque<Command> queue_;
  std::deque<Estimate> history_;
  std::vector<AirEvent> events_;
  Rng rng_;
};

}  // namespace morphnav::sim
