#include "sim/vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace morphnav::sim {

using core::Vec3;
using robot::LocomotionMode;

const char* morphResultName(MorphResult result) {
  switch (result) {
    case MorphResult::kStarted:
      return "started";
    case MorphResult::kAlreadyThere:
      return "already in that configuration";
    case MorphResult::kRefusedBusy:
      return "refused: a morph is running";
    case MorphResult::kRefusedAirborne:
      return "refused: airborne";
    case MorphResult::kRefusedArmed:
      return "refused: motors armed";
    case MorphResult::kRefusedMoving:
      return "refused: moving";
    case MorphResult::kRefusedUnsupported:
      return "refused: configuration not supported";
  }
  return "?";
}

Vehicle::Vehicle(const robot::RobotProfile& profile, const SimParams& params,
                 const core::Pose2& start, double surface_z)
    : profile_(profile),
      params_(params),
      ground_(profile, params.ground, params.seed),
      air_(profile, params.air, params.step_s, params.seed),
      joints_(profile, params.joints),
      battery_(profile.battery, params.battery),
      pose_(core::Pose3::fromXyzYaw(start.x, start.y, surface_z, start.yaw)) {
  joints_.setConfiguration(LocomotionMode::kGround);
  air_.reset(pose_.position, start.yaw);
  kin_.orientation = pose_.orientation;
}

bool Vehicle::inConfiguration(LocomotionMode mode) const {
  return joints_.configuration() == mode;
}

void Vehicle::event(SimEventType type, std::string text) {
  events_.push_back({type, now_ns_, pose_.position, std::move(text)});
}

std::vector<SimEvent> Vehicle::takeEvents() {
  std::vector<SimEvent> out;
  out.swap(events_);
  return out;
}

bool Vehicle::setWheelSpeeds(const robot::WheelSpeeds& rad_per_s) {
  if (!inConfiguration(LocomotionMode::kGround)) return false;
  ground_.setWheelSpeeds(rad_per_s);
  return true;
}

bool Vehicle::setJointTarget(int joint, double rad) {
  if (!air_.landed()) return false;
  return joints_.setTarget(joint, rad);
}

bool Vehicle::setJointTargets(const robot::JointAngles& rad) {
  if (!air_.landed()) return false;
  return joints_.setTargets(rad);
}

MorphResult Vehicle::requestMorph(LocomotionMode target) {
  MorphResult r = MorphResult::kStarted;
  const double speed = std::max(std::abs(ground_.wheelTwist().linear), vel_.norm());
  if (target == LocomotionMode::kMip) {
    r = MorphResult::kRefusedUnsupported;
  } else if (joints_.morphing()) {
    r = MorphResult::kRefusedBusy;
  } else if (inConfiguration(target)) {
    return MorphResult::kAlreadyThere;
  } else if (!air_.landed()) {
    r = MorphResult::kRefusedAirborne;
  } else if (air_.armed()) {
    r = MorphResult::kRefusedArmed;
  } else if (speed > 0.01 || std::abs(ground_.wheelTwist().angular) > 0.01) {
    r = MorphResult::kRefusedMoving;
  }
  if (r != MorphResult::kStarted) {
    event(SimEventType::kMorphRefused, morphResultName(r));
    return r;
  }
  ground_.halt();
  joints_.startMorph(target);
  event(SimEventType::kMorphStarted,
        std::string("to ") + std::string(robot::configurationName(target)));
  return r;
}

MorphState Vehicle::morphState() const {
  return {joints_.configuration(), joints_.morphing(), joints_.morphTarget(),
          joints_.morphProgress()};
}

bool Vehicle::arm() {
  if (!inConfiguration(LocomotionMode::kAir) || battery_.depleted()) return false;
  return air_.arm();
}

bool Vehicle::disarm(bool force) {
  return air_.disarm(force);
}

bool Vehicle::takeoff(double altitude_above_surface) {
  return inConfiguration(LocomotionMode::kAir) && air_.takeoff(altitude_above_surface);
}

bool Vehicle::land() {
  return air_.land();
}

void Vehicle::setPositionTarget(const Vec3& position, std::optional<double> yaw) {
  air_.setPositionTarget(position, yaw);
}

void Vehicle::setTrajectoryTarget(const Vec3& position, const Vec3& velocity,
                                  const Vec3& acceleration, std::optional<double> yaw) {
  air_.setTrajectoryTarget(position, velocity, acceleration, yaw);
}

AirState Vehicle::airState() const {
  AirState s;
  s.phase = air_.phase();
  s.armed = air_.armed();
  s.landed = air_.landed();
  s.position = pose_.position;
  s.velocity = vel_;
  s.yaw = pose_.yaw();
  s.yaw_rate = kin_.angular_velocity_body.z();
  s.body_rates = kin_.angular_velocity_body;
  s.active_target = air_.activeTarget();
  s.thrust_n = air_.thrustN();
  return s;
}

EnergyBucket Vehicle::bucket() const {
  if (inConfiguration(LocomotionMode::kGround)) return EnergyBucket::kGround;
  if (inConfiguration(LocomotionMode::kAir)) return EnergyBucket::kAir;
  return EnergyBucket::kTransition;
}

robot::BoxSize Vehicle::box() const {
  const double s = joints_.spread();
  const auto& a = profile_.ugv;
  const auto& b = profile_.uas;
  return {a.length + s * (b.length - a.length), a.width + s * (b.width - a.width),
          a.height + s * (b.height - a.height)};
}

Vec3 Vehicle::collisionHalfExtents() const {
  const auto b = box();
  const double margin = params_.ground.contact_margin_m;
  return {0.5 * b.length, 0.5 * b.width, 0.5 * std::max(0.01, b.height - margin)};
}

Vec3 Vehicle::collisionCenter() const {
  const auto b = box();
  const double margin = params_.ground.contact_margin_m;
  return pose_.position + Vec3(0, 0, margin + 0.5 * std::max(0.01, b.height - margin));
}

double Vehicle::stepPower(EnergyBucket booked) const {
  double p = params_.battery.avionics_power_w + joints_.powerW();
  switch (booked) {
    case EnergyBucket::kGround: {
      p += drivePowerW(profile_, ground_.wheelSpeeds(), ground_.wheelTwist().linear,
                       kin_.accel_world.dot(pose_.orientation * Vec3::UnitX()));
      break;
    }
    case EnergyBucket::kAir:
      if (air_.thrustN() > 0.0) {
        p += rotorPowerW(profile_, air_.thrustN(), vel_.z());
      } else if (air_.armed()) {
        p += params_.air.armed_idle_power_w;
      }
      break;
    case EnergyBucket::kTransition:
      break;
  }
  return p;
}

void Vehicle::step(std::int64_t now_ns, double dt, double surface_z) {
  now_ns_ = now_ns;
  const Vec3 p_old = pose_.position;
  const Vec3 v_old = vel_;
  const core::Quat q_old = pose_.orientation;
  const bool was_air = inConfiguration(LocomotionMode::kAir);
  const bool was_morphing = joints_.morphing();

  joints_.step(dt);
  if (was_morphing && !joints_.morphing()) event(SimEventType::kMorphCompleted);
  const bool is_air = inConfiguration(LocomotionMode::kAir);
  if (is_air && !was_air) air_.reset(pose_.position, pose_.yaw());

  if (is_air) {
    air_.step(dt, surface_z);
    pose_.position = air_.position();
    pose_.orientation = air_.orientation();
    for (const AirEvent& e : air_.takeEvents()) {
      if (e.type == AirEvent::Type::kTookOff) event(SimEventType::kTookOff);
      if (e.type == AirEvent::Type::kLanded) event(SimEventType::kLanded);
      if (e.type == AirEvent::Type::kHardLanding)
        event(SimEventType::kHardLanding, "vertical speed " + std::to_string(e.vertical_speed));
    }
  } else {
    const Twist2 tw = ground_.step(dt);
    const double yaw0 = pose_.yaw();
    const double mid = yaw0 + 0.5 * tw.angular * dt;  // midpoint rule: exact for straight lines
    pose_.position.x() += tw.linear * std::cos(mid) * dt;
    pose_.position.y() += tw.linear * std::sin(mid) * dt;
    if (surface_z < pose_.position.z() - params_.ground.max_step_drop_m)
      event(SimEventType::kFall,
            "surface dropped by " + std::to_string(pose_.position.z() - surface_z) + " m");
    pose_.position.z() = surface_z;
    pose_.orientation = core::quatFromYaw(core::wrapAngle(yaw0 + tw.angular * dt));
  }

  vel_ = (pose_.position - p_old) / dt;
  kin_.orientation = pose_.orientation;
  kin_.accel_world = (vel_ - v_old) / dt;
  Eigen::Quaterniond dq = q_old.conjugate() * pose_.orientation;
  if (dq.w() < 0.0) dq.coeffs() = -dq.coeffs();
  kin_.angular_velocity_body = 2.0 * dq.vec() / dt;

  // A step in which the morph ran (even if it finished) is transition energy.
  const EnergyBucket booked = was_morphing ? EnergyBucket::kTransition : bucket();
  power_w_ = stepPower(booked);
  battery_.draw(power_w_, dt, booked);
  if (battery_.depleted() && !depleted_reported_) {
    depleted_reported_ = true;
    event(SimEventType::kBatteryDepleted);
  }
  if (battery_.browningOut() && !brownout_reported_) {
    brownout_reported_ = true;
    event(SimEventType::kBrownout, "load " + std::to_string(power_w_) + " W");
  }
}

void Vehicle::blockAt(const core::Pose3& pose) {
  pose_ = pose;
  vel_.setZero();
  kin_.accel_world.setZero();
  kin_.angular_velocity_body.setZero();
  ground_.halt();
  air_.blockAt(pose.position);
}

}  // namespace morphnav::sim
