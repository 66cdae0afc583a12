#include "sim/fc/sim_arducopter.hpp"

#include <cmath>
#include <limits>

#include "core/frames.hpp"

namespace morphnav::sim::fc {

namespace mav = drivers::mavlink;
using mav::MavLandedState;
using mav::MavResult;

namespace {
constexpr float kForceDisarmMagic = 21196.0f;
constexpr double kDefaultStreamHz = 4.0;
constexpr std::uint8_t res(MavResult r) {
  return static_cast<std::uint8_t>(r);
}
bool streamable(std::uint32_t id) {
  switch (id) {
    case mav::SysStatus::kId:
    case mav::Attitude::kId:
    case mav::LocalPositionNed::kId:
    case mav::PositionTargetLocalNed::kId:
    case mav::BatteryStatus::kId:
    case mav::ExtendedSysState::kId:
    case mav::EkfStatusReport::kId:
    case mav::Heartbeat::kId:
      return true;
    default:
      return false;
  }
}
}  // namespace

SimArduCopter::SimArduCopter(drivers::ByteStream& link, Airframe& airframe,
                             const core::Clock& clock, SimFcConfig config)
    : link_(link),
      airframe_(airframe),
      clock_(clock),
      cfg_(config),
      encoder_(config.sysid, config.compid),
      start_ns_(clock.nowNs()),
      next_heartbeat_ns_(clock.nowNs()),
      mode_(config.initial_mode),
      nav_(config.ext_nav) {}

std::uint32_t SimArduCopter::bootMs() const {
  return static_cast<std::uint32_t>((clock_.nowNs() - start_ns_) / 1'000'000);
}

template <class M>
void SimArduCopter::send(const M& m) {
  if (faults_.mute) return;
  link_.write(encoder_.encode(m).view());
}

void SimArduCopter::update() {
  nav_.recordTruth(clock_.nowNs(), airframe_.state());
  std::array<std::uint8_t, 4096> buf;
  for (std::size_t n; (n = link_.read(buf)) > 0;)
    parser_.parse({buf.data(), n}, [this](const mav::Message& m) { handle(m); });
  updateLandedState();
  updateEkfHealth();
  stopStaleMovingTarget();
  commandTarget(false);

  const std::int64_t now = clock_.nowNs();
  if (now >= next_heartbeat_ns_) {
    sendStream(mav::Heartbeat::kId);
    next_heartbeat_ns_ =
        std::max(next_heartbeat_ns_ + core::secondsToNs(cfg_.heartbeat_period_s), now + 1);
  }
  for (const auto& [id, period] : intervals_) {
    std::int64_t& due = next_due_ns_[id];
    if (now < due) continue;
    sendStream(id);
    due = std::max(due + core::secondsToNs(period), now + 1);
  }
}

void SimArduCopter::updateLandedState() {
  const AirframeState s = airframe_.state();
  const std::int64_t now = clock_.nowNs();
  switch (landed_) {
    case MavLandedState::kTakeoff:
      if (estimate().position.z() >= takeoff_target_z_ - cfg_.takeoff_tolerance_m)
        landed_ = MavLandedState::kInAir;
      break;
    case MavLandedState::kInAir:
    case MavLandedState::kLanding:
      if (s.landed) {
        landed_ = MavLandedState::kOnGround;
        guided_target_.reset();
        // LAND mode disarms once on the ground, as ArduCopter does.
        if (mode_ == mav::copter_mode::kLand && s.armed) airframe_.disarmMotors();
        armed_on_ground_since_ns_ = now;
      }
      break;
    default:
      break;
  }
  if (landed_ == MavLandedState::kOnGround && airframe_.state().armed) {
    if (!armed_on_ground_since_ns_) armed_on_ground_since_ns_ = now;
    if (now - *armed_on_ground_since_ns_ >= core::secondsToNs(cfg_.disarm_delay_s)) {
      airframe_.disarmMotors();
      statusText(mav::mav_severity::kInfo, "Disarming: auto disarm on ground");
    }
  } else {
    armed_on_ground_since_ns_.reset();
  }
}

void SimArduCopter::handle(const mav::Message& m) {
  switch (m.msgid) {
    case mav::CommandLong::kId: {
      const auto c = *m.as<mav::CommandLong>();
      if (c.target_system != cfg_.sysid && c.target_system != 0) return;
      onCommand(c);
      break;
    }
    case mav::SetMode::kId: {
      const auto s = *m.as<mav::SetMode>();
      if (s.target_system == cfg_.sysid && (s.base_mode & mav::mode_flag::kCustomModeEnabled))
        doSetMode(s.custom_mode);
      break;
    }
    case mav::SetPositionTargetLocalNed::kId:
      onTarget(*m.as<mav::SetPositionTargetLocalNed>());
      break;
    case mav::SetGpsGlobalOrigin::kId: {
      const auto o = *m.as<mav::SetGpsGlobalOrigin>();
      if (!origin_) {  // the EKF origin cannot be moved once set
        origin_ = mav::GpsGlobalOrigin{o.latitude, o.longitude, o.altitude, o.time_usec};
      }
      send(*origin_);
      break;
    }
    case mav::VisionPositionEstimate::kId:
    case mav::Odometry::kId:
      onVision(m);
      break;
    case mav::Heartbeat::kId:
      gcs_sysid_ = m.sysid;
      gcs_compid_ = m.compid;
      break;
    default:
      break;
  }
}

void SimArduCopter::onCommand(const mav::CommandLong& c) {
  std::uint8_t result = res(MavResult::kUnsupported);
  switch (c.command) {
    case mav::mav_cmd::kDoSetMode:
      result = (static_cast<int>(c.param1) & mav::mode_flag::kCustomModeEnabled)
                   ? doSetMode(static_cast<std::uint32_t>(c.param2))
                   : res(MavResult::kFailed);
      break;
    case mav::mav_cmd::kComponentArmDisarm:
      result = doArm(c.param1 == 1.0f, c.param2 == kForceDisarmMagic);
      break;
    case mav::mav_cmd::kNavTakeoff:
      result = doTakeoff(c.param7);
      break;
    case mav::mav_cmd::kNavLand:
      result = doLand();
      break;
    case mav::mav_cmd::kSetMessageInterval:
      result = doSetInterval(static_cast<std::uint32_t>(c.param1), c.param2);
      break;
    case mav::mav_cmd::kRequestMessage:
      result = sendStream(static_cast<std::uint32_t>(c.param1)) ? res(MavResult::kAccepted)
                                                                : res(MavResult::kDenied);
      break;
    default:
      break;
  }
  ack(c.command, result);
}

std::uint8_t SimArduCopter::doSetMode(std::uint32_t mode) {
  if (!mav::isCopterMode(mode)) return res(MavResult::kFailed);
  const AirframeState s = airframe_.state();
  if (mode == mav::copter_mode::kLand && !s.landed) {
    airframe_.land();
    landed_ = MavLandedState::kLanding;
    guided_target_.reset();
  } else if (mode_ == mav::copter_mode::kLand && mode != mode_ && !s.landed) {
    airframe_.setPositionTarget(s.position, std::nullopt);  // leaving LAND: hold here
    landed_ = MavLandedState::kInAir;
    guided_target_ = GuidedTarget{estimate().position, std::nullopt};
    applied_offset_ = -nav_.positionError(), applied_yaw_offset_ = -nav_.yawError();
  }
  mode_ = mode;
  return res(MavResult::kAccepted);
}

std::uint8_t SimArduCopter::doArm(bool arm, bool force) {
  const AirframeState s = airframe_.state();
  if (arm) {
    if (s.armed) return res(MavResult::kAccepted);
    if (!airframe_.uasConfiguration()) {
      statusText(mav::mav_severity::kCritical, "PreArm: robot not in UAS configuration");
      return res(MavResult::kFailed);
    }
    if (mode_ == mav::copter_mode::kLand) {
      statusText(mav::mav_severity::kCritical, "Arm: Mode not armable");
      return res(MavResult::kFailed);
    }
    if (mode_ == mav::copter_mode::kGuided && !nav_.healthy(clock_.nowNs())) {
      statusText(mav::mav_severity::kCritical, "PreArm: Need Position Estimate");
      return res(MavResult::kFailed);
    }
    if (!airframe_.armMotors()) return res(MavResult::kFailed);
    landed_ = MavLandedState::kOnGround;
    armed_on_ground_since_ns_ = clock_.nowNs();
    return res(MavResult::kAccepted);
  }
  if (!s.armed) return res(MavResult::kAccepted);
  if (landed_ != MavLandedState::kOnGround && !force) return res(MavResult::kFailed);
  return airframe_.disarmMotors() ? res(MavResult::kAccepted) : res(MavResult::kFailed);
}

std::uint8_t SimArduCopter::doTakeoff(float altitude_m) {
  // ArduCopter: do_user_takeoff() fails (MAV_RESULT_FAILED) unless armed, landed, in a mode
  // that allows it (GUIDED here) and with a positive altitude.
  const AirframeState s = airframe_.state();
  if (mode_ != mav::copter_mode::kGuided || !s.armed || landed_ != MavLandedState::kOnGround ||
      !(altitude_m > 0.0f) || !std::isfinite(altitude_m) || !nav_.healthy(clock_.nowNs()))
    return res(MavResult::kFailed);
  if (!airframe_.takeoff(altitude_m)) return res(MavResult::kFailed);
  takeoff_target_z_ = estimate().position.z() + altitude_m;
  guided_target_.reset();  // a new flight starts from its own climb
  landed_ = MavLandedState::kTakeoff;
  return res(MavResult::kAccepted);
}

std::uint8_t SimArduCopter::doLand() {
  return doSetMode(mav::copter_mode::kLand);
}

std::uint8_t SimArduCopter::doSetInterval(std::uint32_t msgid, float interval_us) {
  if (!streamable(msgid)) return res(MavResult::kDenied);
  if (interval_us < 0) {
    intervals_.erase(msgid);
  } else {
    intervals_[msgid] = interval_us == 0 ? 1.0 / kDefaultStreamHz : interval_us * 1e-6;
    next_due_ns_[msgid] = clock_.nowNs();
  }
  return res(MavResult::kAccepted);
}

void SimArduCopter::onTarget(const mav::SetPositionTargetLocalNed& t) {
  if (t.target_system != cfg_.sysid || t.coordinate_frame != mav::mav_frame::kLocalNed) return;
  if (mode_ != mav::copter_mode::kGuided || landed_ != MavLandedState::kInAir) return;
  // Position set-points, with velocity and acceleration feed-forward when their bits are clear
  // (a force instead of an acceleration is not modelled: ignored, as ArduCopter does).
  namespace tm = mav::type_mask;
  if ((t.type_mask & tm::kIgnorePosition) != 0) return;
  const core::Vec3 ned(t.x, t.y, t.z), vel(t.vx, t.vy, t.vz), acc(t.afx, t.afy, t.afz);
  const bool use_vel = (t.type_mask & tm::kIgnoreVelocity) == 0;
  const bool use_acc = (t.type_mask & (tm::kIgnoreAccel | tm::kForce)) == 0;
  if (!ned.allFinite() || (use_vel && !vel.allFinite()) || (use_acc && !acc.allFinite())) return;
  std::optional<double> yaw;
  if (!(t.type_mask & tm::kIgnoreYaw) && std::isfinite(t.yaw)) yaw = core::yawNedToEnu(t.yaw);
  guided_target_ =
      GuidedTarget{core::nedToEnu(ned), yaw, use_vel ? core::nedToEnu(vel) : core::Vec3::Zero(),
                   use_acc ? core::nedToEnu(acc) : core::Vec3::Zero(), clock_.nowNs()};
  commandTarget(true);
  mav::PositionTargetLocalNed echo;
  static_cast<mav::LocalTarget&>(echo) = t;
  echo.time_boot_ms = bootMs();
  last_target_ = echo;
}

void SimArduCopter::ack(std::uint16_t command, std::uint8_t result) {
  if (faults_.drop_acks || faults_.drop_next_acks > 0) {
    if (faults_.drop_next_acks > 0) --faults_.drop_next_acks;
    ++acks_dropped_;
    return;
  }
  mav::CommandAck a;
  a.command = command;
  a.result = result;
  a.target_system = gcs_sysid_;
  a.target_component = gcs_compid_;
  send(a);
}

void SimArduCopter::statusText(std::uint8_t severity, const std::string& text) {
  mav::StatusText t;
  t.severity = severity;
  for (std::size_t i = 0; i < t.text.size() && i < text.size(); ++i)
    t.text[i] = text[i];
  send(t);
}

bool SimArduCopter::sendStream(std::uint32_t msgid) {
  const AirframeState s = airframe_.state();
  switch (msgid) {
    case mav::Heartbeat::kId: {
      mav::Heartbeat hb;
      hb.type = mav::mav_type::kQuadrotor;
      hb.autopilot = mav::mav_autopilot::kArdupilotMega;
      hb.base_mode = mav::mode_flag::kCustomModeEnabled | mav::mode_flag::kStabilizeEnabled;
      if (mode_ == mav::copter_mode::kGuided) hb.base_mode |= mav::mode_flag::kGuidedEnabled;
      if (s.armed) hb.base_mode |= mav::mode_flag::kSafetyArmed;
      hb.custom_mode = mode_;
      hb.system_status = s.armed ? mav::mav_state::kActive : mav::mav_state::kStandby;
      send(hb);
      return true;
    }
    case mav::LocalPositionNed::kId: {
      const NavEstimate est = estimate();
      if (!est.healthy) return true;  // ArduPilot sends no LOCAL_POSITION_NED without a position
      const core::Vec3 p = core::enuToNed(est.position), v = core::enuToNed(s.velocity);
      mav::LocalPositionNed lp;
      lp.time_boot_ms = bootMs();
      lp.x = float(p.x()), lp.y = float(p.y()), lp.z = float(p.z());
      lp.vx = float(v.x()), lp.vy = float(v.y()), lp.vz = float(v.z());
      send(lp);
      return true;
    }
    case mav::Attitude::kId: {
      const core::Vec3 rpy = core::rpyOf(core::orientationEnuFluToNedFrd(s.orientation));
      mav::Attitude a;
      a.time_boot_ms = bootMs();
      // Roll/pitch from the IMU (truth); yaw is the estimate's (ENU error = -NED error).
      a.roll = float(rpy.x()), a.pitch = float(rpy.y());
      a.yaw = float(core::wrapAngle(rpy.z() - nav_.yawError()));
      // FLU -> FRD body rates: y and z flip sign.
      a.rollspeed = float(s.body_rates.x()), a.pitchspeed = float(-s.body_rates.y());
      a.yawspeed = float(-s.body_rates.z());
      send(a);
      return true;
    }
    case mav::ExtendedSysState::kId: {
      mav::ExtendedSysState e;
      e.landed_state = static_cast<std::uint8_t>(landed_);
      send(e);
      return true;
    }
    case mav::BatteryStatus::kId:
    case mav::SysStatus::kId: {
      const AirframeBattery b = airframe_.battery();
      const auto mv = static_cast<std::uint16_t>(std::clamp(b.voltage_v * 1000.0, 0.0, 65534.0));
      const auto ca = static_cast<std::int16_t>(std::clamp(b.current_a * 100.0, -32768.0, 32767.0));
      const auto pct = static_cast<std::int8_t>(std::clamp(b.remaining_pct, -1, 100));
      if (msgid == mav::SysStatus::kId) {
        mav::SysStatus st;
        st.voltage_battery = mv, st.current_battery = ca, st.battery_remaining = pct;
        send(st);
      } else {
        mav::BatteryStatus bs;
        bs.voltages.fill(std::numeric_limits<std::uint16_t>::max());
        bs.voltages[0] = mv;
        bs.current_battery = ca;
        bs.current_consumed = static_cast<std::int32_t>(b.consumed_mah);
        bs.battery_remaining = pct;
        bs.temperature = std::numeric_limits<std::int16_t>::max();  // unknown
        send(bs);
      }
      return true;
    }
    case mav::PositionTargetLocalNed::kId:
      if (last_target_) send(*last_target_);
      return true;
    case mav::EkfStatusReport::kId: {
      namespace f = mav::ekf_flag;
      mav::EkfStatusReport r;
      r.flags = f::kAttitude | f::kVelocityHoriz | f::kVelocityVert;  // IMU-propagated
      if (estimate().healthy) {
        r.flags |= f::kPosHorizRel | f::kPosHorizAbs | f::kPosVertAbs | f::kPredPosHorizRel |
                   f::kPredPosHorizAbs;
      } else {
        r.flags |= f::kConstPosMode;
        r.pos_horiz_variance = r.pos_vert_variance = 1.0f;  // test ratio at the failsafe limit
      }
      send(r);
      return true;
    }
    default:
      return false;
  }
}

}  // namespace morphnav::sim::fc
