#include "sim/air_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "core/clock.hpp"
#include "core/units.hpp"

namespace morphnav::sim {
namespace {
using core::Vec3;

// ArduPilot's sqrt_controller: linear near the target, sqrt (constant deceleration) far away.
double sqrtController(double error, double p, double accel) {
  const double linear_dist = accel / (p * p);
  const double e = std::abs(error);
  const double out = e > linear_dist ? std::sqrt(2.0 * accel * (e - 0.5 * linear_dist)) : p * e;
  return std::copysign(out, error);
}

Eigen::Vector2d limitNorm(const Eigen::Vector2d& v, double max) {
  const double n = v.norm();
  return n > max ? Eigen::Vector2d(v * (max / n)) : v;
}
}  // namespace

const char* flightPhaseName(FlightPhase phase) {
  switch (phase) {
    case FlightPhase::kDisarmed:
      return "disarmed";
    case FlightPhase::kArmedLanded:
      return "armed_landed";
    case FlightPhase::kTakingOff:
      return "taking_off";
    case FlightPhase::kFlying:
      return "flying";
    case FlightPhase::kLanding:
      return "landing";
  }
  return "?";
}

AirVehicle::AirVehicle(const robot::RobotProfile& profile, const AirSimParams& params,
                       double step_s, std::uint64_t seed)
    : profile_(profile),
      params_(params),
      latency_ns_(core::secondsToNs(params.command_latency_s)),
      delay_steps_(static_cast<std::size_t>(std::llround(params.feedback_delay_s / step_s))),
      vel_delay_steps_(static_cast<std::size_t>(std::llround(params.velocity_delay_s / step_s))),
      rng_(makeRng(seed, RngStream::kWind)) {}

void AirVehicle::reset(const Vec3& position, double yaw) {
  phase_ = FlightPhase::kDisarmed;
  p_ = position;
  v_ = a_rotor_ = a_cmd_ = vel_integral_ = target_v_ = target_a_ = Vec3::Zero();
  ref_p_ = position;
  ref_v_ = ref_a_ = Vec3::Zero();
  on_surface_ = true;
  touch_time_ = 0.0;
  yaw_ = target_yaw_ = yaw;
  yaw_rate_ = yaw_rate_cmd_ = 0.0;
  has_target_ = false;
  queue_.clear();
  history_.clear();
  thrust_n_ = 0.0;
}

bool AirVehicle::arm() {
  if (!landed()) return false;
  phase_ = FlightPhase::kArmedLanded;
  return true;
}

bool AirVehicle::disarm(bool force) {
  if (!landed() && !force) return false;
  phase_ = FlightPhase::kDisarmed;
  queue_.clear();
  has_target_ = false;
  return true;
}

bool AirVehicle::takeoff(double altitude_above_surface) {
  if (phase_ != FlightPhase::kArmedLanded || !(altitude_above_surface > 0.0)) return false;
  queue_.push_back({CmdKind::kTakeoff, now_ns_ + latency_ns_, Vec3::Zero(), std::nullopt,
                    std::min(altitude_above_surface, profile_.air.max_altitude)});
  return true;
}

bool AirVehicle::land() {
  if (landed()) return false;
  queue_.push_back({CmdKind::kLand, now_ns_ + latency_ns_, Vec3::Zero(), std::nullopt, 0.0});
  return true;
}

void AirVehicle::setPositionTarget(const Vec3& position, std::optional<double> yaw) {
  if (!position.allFinite() || (yaw && !std::isfinite(*yaw))) return;
  queue_.push_back({CmdKind::kTarget, now_ns_ + latency_ns_, position, yaw, 0.0});
}

void AirVehicle::setTrajectoryTarget(const Vec3& position, const Vec3& velocity,
                                     const Vec3& acceleration, std::optional<double> yaw) {
  if (!position.allFinite() || !velocity.allFinite() || !acceleration.allFinite() ||
      (yaw && !std::isfinite(*yaw)))
    return;
  queue_.push_back(
      {CmdKind::kTarget, now_ns_ + latency_ns_, position, yaw, 0.0, velocity, acceleration});
}

std::optional<Vec3> AirVehicle::activeTarget() const {
  if (!has_target_) return std::nullopt;
  return target_;
}

std::vector<AirEvent> AirVehicle::takeEvents() {
  std::vector<AirEvent> out;
  out.swap(events_);
  return out;
}

core::Quat AirVehicle::orientation() const {
  const Vec3 thrust_dir = a_rotor_ + Vec3(0, 0, profile_.gravity);
  const core::Quat tilt = core::Quat::FromTwoVectors(Vec3::UnitZ(), thrust_dir.normalized());
  return (tilt * core::quatFromYaw(yaw_)).normalized();
}

void AirVehicle::apply(const Command& c, double surface_z) {
  switch (c.kind) {
    case CmdKind::kTakeoff:
      if (phase_ != FlightPhase::kArmedLanded) return;  // disarmed meanwhile
      phase_ = FlightPhase::kTakingOff;
      target_ = Vec3(p_.x(), p_.y(), surface_z + c.altitude);
      target_yaw_ = yaw_;
      target_v_ = target_a_ = Vec3::Zero();
      has_target_ = true;
      ref_p_ = p_;
      ref_v_ = ref_a_ = Vec3::Zero();
      return;
    case CmdKind::kLand:
      if (landed()) return;
      phase_ = FlightPhase::kLanding;
      target_ = ref_p_;  // hold the horizontal reference, descend
      target_v_ = target_a_ = Vec3::Zero();
      return;
    case CmdKind::kTarget:
      // ArduCopter ignores guided targets until airborne; a target ends the take-off climb.
      if (landed() || phase_ == FlightPhase::kLanding) return;
      phase_ = FlightPhase::kFlying;
      target_ = c.position;
      target_v_ = c.velocity;
      target_a_ = c.acceleration;
      target_since_ns_ = now_ns_;
      if (c.yaw) target_yaw_ = *c.yaw;
      has_target_ = true;
      return;
  }
}

Vec3 AirVehicle::wind(double dt) {
  if (!params_.wind_enabled) return Vec3::Zero();
  const double a = std::exp(-dt / params_.gust_time_constant_s);
  const double b = std::sqrt(1.0 - a * a) * params_.gust_sigma_mps;
  for (int i = 0; i < 3; ++i)
    gust_[i] = a * gust_[i] + b * rng_.gaussian();
  return params_.wind_mean_mps + gust_;
}

void AirVehicle::advanceTarget(double dt) {
  // ModeGuided::posvelaccel_control_run: the target moves on with its own velocity and
  // acceleration; after the guided timeout without a new one it stops where it is.
  if (target_v_.isZero() && target_a_.isZero()) return;
  if (now_ns_ - target_since_ns_ > core::secondsToNs(params_.guided_timeout_s)) {
    target_v_ = target_a_ = Vec3::Zero();
    return;
  }
  target_ += target_v_ * dt + 0.5 * target_a_ * dt * dt;
  target_v_ += target_a_ * dt;
}

void AirVehicle::shapeReference(double dt, double surface_z) {
  // AC_PosControl input shaping (input_pos_vel_accel_xy / _z): a kinematic reference moves
  // towards the target within the speed, acceleration and jerk limits, with the target's
  // velocity and acceleration as feed-forward; it is exact (no delay), the feedback below is not.
  const auto& lim = profile_.air;
  Vec3 v_des;
  const Eigen::Vector2d e_xy = (target_ - ref_p_).head<2>();
  const double d = e_xy.norm();
  const Eigen::Vector2d correction =
      d > 1e-12 ? Eigen::Vector2d(
                      e_xy / d *
                      std::min(lim.max_speed, sqrtController(d, params_.pos_p_xy, lim.max_accel)))
                : Eigen::Vector2d::Zero();
  v_des.head<2>() = limitNorm(target_v_.head<2>() + correction, lim.max_speed);
  if (phase_ == FlightPhase::kLanding) {
    const double height = ref_p_.z() - surface_z;
    v_des.z() = -(height > params_.land_slow_height_m ? lim.descent_rate : params_.land_speed_mps);
  } else {
    v_des.z() = std::clamp(target_v_.z() + sqrtController(target_.z() - ref_p_.z(), params_.pos_p_z,
                                                          params_.max_accel_z),
                           -lim.descent_rate, lim.climb_rate);
  }
  Vec3 a_des = target_a_ + params_.vel_p_xy * (v_des - ref_v_);
  a_des.head<2>() = limitNorm(a_des.head<2>(), lim.max_accel);
  a_des.z() = std::clamp(a_des.z(), -params_.max_accel_z, params_.max_accel_z);
  const Vec3 da = a_des - ref_a_;
  const double max_da = params_.max_jerk * dt;
  ref_a_ += da.norm() > max_da ? Vec3(da * (max_da / da.norm())) : da;
  ref_v_ += ref_a_ * dt;
  ref_p_ += ref_v_ * dt;
}

void AirVehicle::control(double dt, double surface_z, const Estimate& est) {
  const auto& lim = profile_.air;
  const double g = profile_.gravity;
  shapeReference(dt, surface_z);
  // Position P + velocity PI around the reference, with its velocity/acceleration feed-forward,
  // acting on the delayed estimate.
  Vec3 v_dem = ref_v_ + Vec3(params_.pos_p_xy * (ref_p_.x() - est.p.x()),
                             params_.pos_p_xy * (ref_p_.y() - est.p.y()),
                             params_.pos_p_z * (ref_p_.z() - est.p.z()));
  v_dem.head<2>() = limitNorm(v_dem.head<2>(), lim.max_speed);  // as AC_PosControl
  if (phase_ != FlightPhase::kLanding)
    v_dem.z() = std::clamp(v_dem.z(), -lim.descent_rate, lim.climb_rate);
  const Vec3 ev = v_dem - est.v;
  const double a_xy_max = std::min(2.0 * lim.max_accel, g * std::tan(params_.max_lean_rad));
  Eigen::Vector2d integ = vel_integral_.head<2>() + params_.vel_i_xy * ev.head<2>() * dt;
  vel_integral_.head<2>() = limitNorm(integ, 0.25 * a_xy_max);
  const Eigen::Vector2d a_xy = limitNorm(
      ref_a_.head<2>() + params_.vel_p_xy * ev.head<2>() + vel_integral_.head<2>(), a_xy_max);
  const double a_z =
      std::clamp(ref_a_.z() + params_.vel_p_z * ev.z(), -params_.max_accel_z, params_.max_accel_z);
  a_cmd_ = Vec3(a_xy.x(), a_xy.y(), a_z);
  // First-order attitude (xy) and thrust (z) response.
  const double kxy = 1.0 - std::exp(-dt / params_.attitude_time_constant_s);
  const double kz = 1.0 - std::exp(-dt / params_.thrust_time_constant_s);
  a_rotor_.x() += kxy * (a_cmd_.x() - a_rotor_.x());
  a_rotor_.y() += kxy * (a_cmd_.y() - a_rotor_.y());
  a_rotor_.z() += kz * (a_cmd_.z() - a_rotor_.z());

  // Heading: sqrt controller on the delayed yaw, rate and yaw-acceleration limits, lag.
  const double rate_des = std::clamp(
      sqrtController(core::angleDiff(target_yaw_, est.yaw), params_.yaw_p, params_.yaw_accel_max),
      -lim.max_yaw_rate, lim.max_yaw_rate);
  yaw_rate_cmd_ +=
      std::clamp(rate_des - yaw_rate_cmd_, -params_.yaw_accel_max * dt, params_.yaw_accel_max * dt);
  yaw_rate_ += (1.0 - std::exp(-dt / params_.yaw_time_constant_s)) * (yaw_rate_cmd_ - yaw_rate_);
}

void AirVehicle::step(double dt, double surface_z) {
  now_ns_ += core::secondsToNs(dt);
  while (!queue_.empty() && queue_.front().due_ns <= now_ns_) {
    apply(queue_.front(), surface_z);
    queue_.pop_front();
  }
  history_.push_back({p_, v_, yaw_});
  while (history_.size() > delay_steps_ + 1)
    history_.pop_front();
  // Position and yaw come from the late vision pose; velocity from the IMU-propagated EKF.
  Estimate est = history_.front();
  est.v = history_[history_.size() - 1 - std::min(vel_delay_steps_, history_.size() - 1)].v;

  const double g = profile_.gravity;
  const bool powered = phase_ == FlightPhase::kTakingOff || phase_ == FlightPhase::kFlying ||
                       phase_ == FlightPhase::kLanding;
  if (powered) {
    if (phase_ == FlightPhase::kFlying) advanceTarget(dt);
    control(dt, surface_z, est);
  } else {
    a_rotor_ = a_cmd_ = vel_integral_ = Vec3::Zero();
    yaw_rate_ = yaw_rate_cmd_ = 0.0;
  }
  // Thrust saturation: scale the demand so the total stays within the rotors' maximum.
  const double max_thrust = profile_.rotor_motors * profile_.max_thrust_per_rotor_kgf * g;
  Vec3 thrust = profile_.mass * (a_rotor_ + Vec3(0, 0, g));
  if (thrust.norm() > max_thrust) {
    thrust *= max_thrust / thrust.norm();
    a_rotor_ = thrust / profile_.mass - Vec3(0, 0, g);
  }
  thrust_n_ = powered ? thrust.norm() : 0.0;

  const Vec3 w = wind(dt);
  if (powered || !on_surface_) {  // unpowered off the surface: motors cut in flight, it falls
    const Vec3 rel = v_ - w;
    const Vec3 accel = a_rotor_ - params_.drag_coefficient * rel.norm() * rel / profile_.mass -
                       (powered ? Vec3::Zero() : Vec3(0, 0, g));
    v_ += accel * dt;
    p_ += v_ * dt;
    yaw_ = core::wrapAngle(yaw_ + yaw_rate_ * dt);
  }
  contact(dt, surface_z);
}

void AirVehicle::contact(double dt, double surface_z) {
  const bool touching = p_.z() <= surface_z + 1e-4;
  if (!touching) {
    if (on_surface_ && phase_ == FlightPhase::kTakingOff)
      events_.push_back({AirEvent::Type::kTookOff, v_.z()});
    on_surface_ = false;
    touch_time_ = 0.0;
    if (phase_ == FlightPhase::kTakingOff && std::abs(target_.z() - p_.z()) < 0.1)
      phase_ = FlightPhase::kFlying;
    return;
  }
  const bool touchdown = !on_surface_;
  on_surface_ = true;
  if (touchdown && v_.z() < -params_.hard_landing_speed_mps)
    events_.push_back({AirEvent::Type::kHardLanding, v_.z()});
  p_.z() = surface_z;
  if (v_.z() < 0.0) v_.z() = 0.0;
  v_.head<2>() *= std::exp(-dt / 0.05);  // skids to a stop on the surface
  if (landed()) {
    v_.setZero();
    return;
  }
  // Land detector: on the surface, not climbing away, for land_detect_s.
  const bool wants_down = phase_ == FlightPhase::kLanding || a_rotor_.z() <= 0.0;
  touch_time_ = wants_down ? touch_time_ + dt : 0.0;
  if (touch_time_ >= params_.land_detect_s) {
    const bool was_landing = phase_ == FlightPhase::kLanding;
    events_.push_back({AirEvent::Type::kLanded, 0.0});
    phase_ = was_landing ? FlightPhase::kDisarmed : FlightPhase::kArmedLanded;  // LAND disarms
    has_target_ = false;
    v_.setZero();
    a_rotor_ = a_cmd_ = vel_integral_ = ref_v_ = ref_a_ = target_v_ = target_a_ = Vec3::Zero();
    ref_p_ = p_;
    touch_time_ = 0.0;
  }
}

void AirVehicle::blockAt(const Vec3& position) {
  p_ = position;
  v_.setZero();
  a_cmd_ = a_rotor_ = vel_integral_ = Vec3::Zero();
  ref_p_ = position;  // the crash stops the reference too
  ref_v_ = ref_a_ = target_v_ = target_a_ = Vec3::Zero();
}

}  // namespace morphnav::sim
