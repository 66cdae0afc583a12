#pragma once
// The simulated M4: one body with a skid-steer drive, a multirotor, eight joints and a battery.
// World-independent: the caller passes the surface height under the vehicle each step and
// checks the collision box against the world (see Simulation).
//
// Pose convention: the pose origin is the centre of the bottom face of the body box (the
// ground contact point), so at rest pose.z == surface height.
//
// Two command faces mirror the two controllers of the real robot:
//  - MCU (wheels, joints, morph): setWheelSpeeds, encoderCounts, setJointTarget(s), jointAngles,
//    requestMorph, morphState.
//  - Flight controller (guided mode): arm, disarm, takeoff, land, setPositionTarget, airState.

#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "robot/base_controller.hpp"
#include "robot/robot_profile.hpp"
#include "sim/air_vehicle.hpp"
#include "sim/battery_sim.hpp"
#include "sim/ground_vehicle.hpp"
#include "sim/imu_sim.hpp"
#include "sim/joints.hpp"
#include "sim/sim_events.hpp"
#include "sim/sim_params.hpp"

namespace morphnav::sim {

enum class MorphResult {
  kStarted,
  kAlreadyThere,
  kRefusedBusy,  ///< a morph is running
  kRefusedAirborne,
  kRefusedArmed,  ///< motors armed (props could spin while the legs move)
  kRefusedMoving,
  kRefusedUnsupported,  ///< MIP has no joint configuration yet
};
const char* morphResultName(MorphResult result);

struct MorphState {
  std::optional<robot::LocomotionMode> configuration;  ///< empty while between configurations
  bool morphing = false;
  std::optional<robot::LocomotionMode> target;
  double progress = 1.0;
};

struct AirState {
  FlightPhase phase = FlightPhase::kDisarmed;
  bool armed = false;
  bool landed = true;
  core::Vec3 position = core::Vec3::Zero();
  core::Vec3 velocity = core::Vec3::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0;
  core::Vec3 body_rates = core::Vec3::Zero();  ///< FLU, rad/s (from the attitude change)
  std::optional<core::Vec3> active_target;
  double thrust_n = 0.0;
};

class Vehicle {
 public:
  Vehicle(const robot::RobotProfile& profile, const SimParams& params, const core::Pose2& start,
          double surface_z);

  // --- MCU face ---
  /// Ignored (false) unless the joints are in the UGV configuration.
  bool setWheelSpeeds(const robot::WheelSpeeds& rad_per_s);
  robot::WheelSpeeds wheelSpeeds() const { return ground_.wheelSpeeds(); }
  EncoderCounts encoderCounts() const { return ground_.encoderCounts(); }
  /// Refused during a morph and while airborne.
  bool setJointTarget(int joint, double rad);
  bool setJointTargets(const robot::JointAngles& rad);
  const robot::JointAngles& jointAngles() const { return joints_.angles(); }
  const robot::JointAngles& jointTargets() const { return joints_.targets(); }
  MorphResult requestMorph(robot::LocomotionMode target);
  MorphState morphState() const;

  // --- flight-controller face ---
  bool arm();  ///< only in the UAS configuration, landed, battery above 0
  /// Refused in the air unless forced (ArduCopter's force-disarm: the motors stop, it falls).
  bool disarm(bool force = false);
  bool takeoff(double altitude_above_surface);
  bool land();
  void setPositionTarget(const core::Vec3& position, std::optional<double> yaw = std::nullopt);
  /// AirVehicle::setTrajectoryTarget (position, velocity and acceleration feed-forward).
  void setTrajectoryTarget(const core::Vec3& position, const core::Vec3& velocity,
                           const core::Vec3& acceleration,
                           std::optional<double> yaw = std::nullopt);
  AirState airState() const;

  // --- stepping ---
  /// Advances physics by dt; `now_ns` is the time at the end of the step (event stamps).
  void step(std::int64_t now_ns, double dt, double surface_z);
  /// Collision response: put the body back at `pose` and stop all motion.
  void blockAt(const core::Pose3& pose);

  // --- state ---
  const core::Pose3& pose() const { return pose_; }
  const core::Vec3& velocity() const { return vel_; }
  BodyKinematics kinematics() const { return kin_; }
  /// Outer box of the current posture (width interpolated while morphing).
  robot::BoxSize box() const;
  /// Collision box: centre and half extents (bottom raised by the contact margin), yaw.
  core::Vec3 collisionCenter() const;
  core::Vec3 collisionHalfExtents() const;
  /// Which mode the energy of the last step was booked to.
  EnergyBucket bucket() const;
  double powerW() const { return power_w_; }
  const BatterySim& battery() const { return battery_; }
  const GroundVehicle& ground() const { return ground_; }
  const AirVehicle& air() const { return air_; }
  const JointSystem& joints() const { return joints_; }
  const robot::RobotProfile& profile() const { return profile_; }
  std::vector<SimEvent> takeEvents();

 private:
  bool inConfiguration(robot::LocomotionMode mode) const;
  void event(SimEventType type, std::string text = {});
  double stepPower(EnergyBucket booked) const;

  const robot::RobotProfile profile_;
  const SimParams params_;
  GroundVehicle ground_;
  AirVehicle air_;
  JointSystem joints_;
  BatterySim battery_;
  core::Pose3 pose_;
  core::Vec3 vel_ = core::Vec3::Zero();
  BodyKinematics kin_;
  double power_w_ = 0.0;
  std::int64_t now_ns_ = 0;
  bool depleted_reported_ = false, brownout_reported_ = false;
  std::vector<SimEvent> events_;
};

}  // namespace morphnav::sim
