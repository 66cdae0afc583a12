#include "drivers/mavlink/ardupilot_client.hpp"

#include <cmath>
#include <limits>

#include "core/frames.hpp"
#include "drivers/mavlink/enums.hpp"

namespace morphnav::drivers::mavlink {

using robot::CommandState;
using robot::CommandTicket;
using robot::FlightEventType;

namespace {
constexpr std::size_t kMaxStoredStatuses = 1024;

robot::LandedState toLanded(std::uint8_t s) {
  switch (static_cast<MavLandedState>(s)) {
    case MavLandedState::kOnGround:
      return robot::LandedState::kOnGround;
    case MavLandedState::kInAir:
      return robot::LandedState::kInAir;
    case MavLandedState::kTakeoff:
      return robot::LandedState::kTakeoff;
    case MavLandedState::kLanding:
      return robot::LandedState::kLanding;
    default:
      return robot::LandedState::kUnknown;
  }
}

std::string commandName(std::uint16_t c) {
  switch (c) {
    case mav_cmd::kNavLand:
      return "NAV_LAND";
    case mav_cmd::kNavTakeoff:
      return "NAV_TAKEOFF";
    case mav_cmd::kDoSetMode:
      return "DO_SET_MODE";
    case mav_cmd::kComponentArmDisarm:
      return "COMPONENT_ARM_DISARM";
    case mav_cmd::kSetMessageInterval:
      return "SET_MESSAGE_INTERVAL";
    default:
      return "MAV_CMD " + std::to_string(c);
  }
}
}  // namespace

ArdupilotClient::ArdupilotClient(ByteStream& link, const core::Clock& clock, ClientConfig config)
    : link_(link),
      clock_(clock),
      cfg_(std::move(config)),
      encoder_(cfg_.sysid, cfg_.compid),
      vision_encoder_(cfg_.sysid, cfg_.vision_compid),
      start_ns_(clock.nowNs()),
      next_heartbeat_ns_(clock.nowNs()) {
  if (cfg_.signing_key) {
    encoder_.enableSigning(*cfg_.signing_key, cfg_.signing_link_id);
    vision_encoder_.enableSigning(*cfg_.signing_key, cfg_.signing_link_id);
    parser_.setSigning(*cfg_.signing_key, true);
  }
}

std::uint64_t ArdupilotClient::signingTimestamp() const {
  return cfg_.signing_timestamp_at_clock_zero +
         static_cast<std::uint64_t>(std::max<std::int64_t>(0, clock_.nowNs()) / 10'000);
}

std::uint32_t ArdupilotClient::bootMs() const {
  return static_cast<std::uint32_t>((clock_.nowNs() - start_ns_) / 1'000'000);
}

template <class M>
bool ArdupilotClient::send(const M& msg, std::uint8_t compid) {
  FrameEncoder& enc = compid == cfg_.vision_compid ? vision_encoder_ : encoder_;
  const Frame f = enc.encode(msg, signingTimestamp());
  // A datagram is all or nothing: a short write lost the frame.
  const bool ok = link_.write(f.view()) == f.view().size();
  ++(ok ? link_stats_.frames_sent : link_stats_.frames_write_failed);
  return ok;
}

bool ArdupilotClient::ekfHasPosition() const {
  if (!ekf_flags_) return true;  // no report (yet): trust LOCAL_POSITION_NED alone
  return (*ekf_flags_ & ekf_flag::kPosHorizAbs) && !(*ekf_flags_ & ekf_flag::kConstPosMode);
}

void ArdupilotClient::event(FlightEventType type, std::string text) {
  events_.push_back({type, clock_.now(), std::move(text)});
}

std::vector<robot::FlightEvent> ArdupilotClient::takeEvents() {
  std::vector<robot::FlightEvent> out;
  out.swap(events_);
  return out;
}

void ArdupilotClient::update() {
  if (cfg_.signing_key) parser_.setLocalTimestamp(signingTimestamp());
  std::array<std::uint8_t, 4096> buf;
  std::size_t total = 0;
  while (total < cfg_.max_read_bytes_per_update) {
    const std::size_t n = link_.read(buf);
    if (n == 0) break;
    total += n;
    parser_.parse({buf.data(), n}, [this](const Message& m) { handle(m); });
  }

  const std::int64_t now = clock_.nowNs();
  if (state_.position && cfg_.position_timeout_s > 0 &&
      now - last_local_position_ns_ > core::secondsToNs(cfg_.position_timeout_s))
    state_.position.reset();  // a stale estimate is no estimate
  if (state_.connected && now - last_heartbeat_ns_ > core::secondsToNs(cfg_.link_timeout_s)) {
    state_.connected = false;
    event(FlightEventType::kLinkLost,
          "no autopilot heartbeat for " + std::to_string(cfg_.link_timeout_s) + " s");
  }
  if (now >= next_heartbeat_ns_) {
    Heartbeat hb;
    hb.type = mav_type::kOnboardController;
    hb.autopilot = mav_autopilot::kInvalid;
    hb.system_status = mav_state::kActive;
    send(hb);
    next_heartbeat_ns_ =
        std::max(next_heartbeat_ns_ + core::secondsToNs(cfg_.heartbeat_period_s), now + 1);
  }
  if (cfg_.ekf_origin && state_.connected && !origin_acked_ &&
      origin_sends_ <= cfg_.command_retries && now >= next_origin_ns_) {
    SetGpsGlobalOrigin o;
    o.target_system = target_sysid_;
    o.latitude = cfg_.ekf_origin->latitude_e7;
    o.longitude = cfg_.ekf_origin->longitude_e7;
    o.altitude = cfg_.ekf_origin->altitude_mm;
    send(o);
    ++origin_sends_;
    next_origin_ns_ = now + core::secondsToNs(cfg_.command_timeout_s);
  }
  serviceCommands();
}

void ArdupilotClient::handle(const Message& m) {
  if (m.msgid == Heartbeat::kId) {
    onHeartbeat(m, *m.as<Heartbeat>());
    return;
  }
  if (!have_target_ || m.sysid != target_sysid_) return;  // only our autopilot's system
  switch (m.msgid) {
    case CommandAck::kId:
      onAck(*m.as<CommandAck>());
      break;
    case LocalPositionNed::kId: {
      const auto lp = *m.as<LocalPositionNed>();
      last_local_position_ns_ = clock_.nowNs();
      if (ekfHasPosition()) state_.position = core::nedToEnu(core::Vec3(lp.x, lp.y, lp.z));
      state_.velocity = core::nedToEnu(core::Vec3(lp.vx, lp.vy, lp.vz));
      break;
    }
    case EkfStatusReport::kId:
      ekf_flags_ = m.as<EkfStatusReport>()->flags;
      if (!ekfHasPosition()) state_.position.reset();
      break;
    case Attitude::kId:
      state_.yaw = core::yawNedToEnu(m.as<Attitude>()->yaw);
      break;
    case ExtendedSysState::kId:
      state_.landed = toLanded(m.as<ExtendedSysState>()->landed_state);
      break;
    case BatteryStatus::kId: {
      const auto b = *m.as<BatteryStatus>();
      double mv = 0.0;
      for (std::uint16_t v : b.voltages)
        if (v != std::numeric_limits<std::uint16_t>::max()) mv += v;
      if (mv > 0.0) state_.battery_voltage = mv * 1e-3;
      state_.battery_remaining_pct = b.battery_remaining;
      break;
    }
    case SysStatus::kId: {
      const auto s = *m.as<SysStatus>();
      if (s.voltage_battery != std::numeric_limits<std::uint16_t>::max())
        state_.battery_voltage = s.voltage_battery * 1e-3;
      state_.battery_remaining_pct = s.battery_remaining;
      break;
    }
    case GpsGlobalOrigin::kId:
      origin_acked_ = true;
      break;
    case StatusText::kId: {
      const auto t = *m.as<StatusText>();
      std::string text(t.text.data(), t.text.size());
      text.resize(text.find('\0') == std::string::npos ? text.size() : text.find('\0'));
      event(FlightEventType::kStatusText, text);
      break;
    }
    default:
      break;
  }
}

void ArdupilotClient::onHeartbeat(const Message& m, const Heartbeat& hb) {
  // Only an autopilot counts: companions and GCSs send heartbeats too.
  if (hb.autopilot == mav_autopilot::kInvalid || hb.type == mav_type::kGcs ||
      hb.type == mav_type::kOnboardController)
    return;
  if (!have_target_) {
    have_target_ = true;
    target_sysid_ = m.sysid;
    target_compid_ = m.compid;
  }
  if (m.sysid != target_sysid_ || m.compid != target_compid_) return;
  last_heartbeat_ns_ = clock_.nowNs();
  state_.last_heartbeat_s = clock_.now();
  if (!state_.connected) {
    state_.connected = true;
    event(FlightEventType::kLinkRestored,
          "autopilot " + std::to_string(m.sysid) + "/" + std::to_string(m.compid));
    onConnected();
  }
  const bool armed = (hb.base_mode & mode_flag::kSafetyArmed) != 0;
  if (armed != state_.armed)
    event(armed ? FlightEventType::kArmed : FlightEventType::kDisarmed, "");
  state_.armed = armed;
  const std::string name = copterModeName(hb.custom_mode);
  if (name != state_.mode_name) event(FlightEventType::kModeChanged, name);
  state_.custom_mode = hb.custom_mode;
  state_.mode_name = name;
}

void ArdupilotClient::onConnected() {
  for (const StreamRequest& s : cfg_.streams) {
    const float interval_us = s.rate_hz > 0 ? static_cast<float>(1e6 / s.rate_hz) : -1.0f;
    enqueue(mav_cmd::kSetMessageInterval, {static_cast<float>(s.msgid), interval_us, 0, 0, 0, 0, 0},
            true);
  }
  origin_sends_ = 0;
  next_origin_ns_ = clock_.nowNs();
}

CommandTicket ArdupilotClient::enqueue(std::uint16_t command, std::array<float, 7> p, bool internal,
                                       bool urgent) {
  PendingCommand c;
  c.urgent = urgent;
  c.ticket = internal ? 0 : next_ticket_++;
  c.msg.command = command;
  c.msg.param1 = p[0], c.msg.param2 = p[1], c.msg.param3 = p[2], c.msg.param4 = p[3];
  c.msg.param5 = p[4], c.msg.param6 = p[5], c.msg.param7 = p[6];
  c.created_ns = clock_.nowNs();
  if (c.ticket != 0) {
    if (status_.size() >= kMaxStoredStatuses) status_.erase(status_.begin());
    status_[c.ticket] = {CommandState::kPending, ""};
  }
  if (urgent) {
    // Ahead of everything not yet sent (a command already in flight keeps its place).
    auto pos = queue_.begin();
    while (pos != queue_.end() && (pos->attempts > 0 || pos->urgent))
      ++pos;
    queue_.insert(pos, c);
  } else {
    queue_.push_back(c);
  }
  serviceCommands();
  return c.ticket;
}

void ArdupilotClient::serviceCommands() {
  // One command in flight at a time: ArduPilot acks by command id only.
  const std::int64_t now = clock_.nowNs();
  const std::int64_t timeout = core::secondsToNs(cfg_.command_timeout_s);
  while (!queue_.empty()) {
    PendingCommand& c = queue_.front();
    // Silence from the autopilot may be a one-way loss: a LAND still goes out (with retries),
    // everything else waits for the link.
    if (c.attempts == 0 && !state_.connected && !c.urgent) {
      if (now - c.created_ns >= timeout * (cfg_.command_retries + 1)) {
        finishFront(CommandState::kTimedOut, "no autopilot link");
        continue;
      }
      return;
    }
    if (c.attempts > 0 && now < c.deadline_ns) return;
    if (c.attempts > cfg_.command_retries) {
      finishFront(CommandState::kTimedOut, commandName(c.msg.command) + ": no COMMAND_ACK after " +
                                               std::to_string(c.attempts) + " attempts");
      continue;
    }
    c.msg.target_system = target_sysid_;
    c.msg.target_component = target_compid_;
    c.msg.confirmation = static_cast<std::uint8_t>(std::min(c.attempts, 255));  // retry count
    send(c.msg);
    ++c.attempts;
    c.deadline_ns = now + timeout;
    return;
  }
}

void ArdupilotClient::onAck(const CommandAck& ack) {
  if (queue_.empty() || queue_.front().attempts == 0) return;
  PendingCommand& c = queue_.front();
  if (ack.command != c.msg.command) return;
  if (ack.target_system != 0 && ack.target_system != cfg_.sysid) return;
  if (ack.result == static_cast<std::uint8_t>(MavResult::kInProgress)) {
    c.deadline_ns = clock_.nowNs() + core::secondsToNs(cfg_.command_timeout_s);
    return;
  }
  if (ack.result == static_cast<std::uint8_t>(MavResult::kAccepted)) {
    finishFront(CommandState::kAccepted, "MAV_RESULT_ACCEPTED");
  } else {
    finishFront(CommandState::kRejected, mavResultName(ack.result));
  }
  serviceCommands();
}

void ArdupilotClient::finishFront(CommandState state, const std::string& detail) {
  const PendingCommand c = queue_.front();
  queue_.pop_front();
  if (c.ticket != 0) {
    status_[c.ticket] = {state, detail};
  } else if (state != CommandState::kAccepted) {
    const int msgid = static_cast<int>(c.msg.param1);
    event(FlightEventType::kStatusText,
          commandName(c.msg.command) + " " + std::to_string(msgid) + ": " + detail);
  }
}

robot::CommandStatus ArdupilotClient::commandStatus(CommandTicket ticket) const {
  auto it = status_.find(ticket);
  if (it == status_.end()) return {CommandState::kUnknown, ""};
  return it->second;
}

CommandTicket ArdupilotClient::setGuided() {
  return enqueue(mav_cmd::kDoSetMode,
                 {mode_flag::kCustomModeEnabled, copter_mode::kGuided, 0, 0, 0, 0, 0});
}
CommandTicket ArdupilotClient::setLandMode() {
  return enqueue(mav_cmd::kDoSetMode,
                 {mode_flag::kCustomModeEnabled, copter_mode::kLand, 0, 0, 0, 0, 0}, false, true);
}
CommandTicket ArdupilotClient::arm() {
  return enqueue(mav_cmd::kComponentArmDisarm, {1, 0, 0, 0, 0, 0, 0});
}
CommandTicket ArdupilotClient::disarm() {
  return enqueue(mav_cmd::kComponentArmDisarm, {0, 0, 0, 0, 0, 0, 0});
}
CommandTicket ArdupilotClient::takeoff(double altitude_m) {
  return enqueue(mav_cmd::kNavTakeoff, {0, 0, 0, 0, 0, 0, static_cast<float>(altitude_m)});
}
CommandTicket ArdupilotClient::land() {
  return enqueue(mav_cmd::kNavLand, {0, 0, 0, 0, 0, 0, 0}, false, true);
}

void ArdupilotClient::goTo(const core::Vec3& position, std::optional<double> yaw) {
  const core::Vec3 ned = core::enuToNed(position);
  SetPositionTargetLocalNed t;
  t.time_boot_ms = bootMs();
  t.target_system = target_sysid_;
  t.target_component = target_compid_;
  t.coordinate_frame = mav_frame::kLocalNed;
  t.type_mask = yaw ? type_mask::kPositionAndYaw : type_mask::kPositionOnly;
  t.x = static_cast<float>(ned.x());
  t.y = static_cast<float>(ned.y());
  t.z = static_cast<float>(ned.z());
  if (yaw) t.yaw = static_cast<float>(core::yawEnuToNed(*yaw));
  send(t);
}

void ArdupilotClient::followSetpoint(const robot::GuidedSetpoint& sp) {
  SetPositionTargetLocalNed t;
  t.time_boot_ms = bootMs();
  t.target_system = target_sysid_;
  t.target_component = target_compid_;
  t.coordinate_frame = mav_frame::kLocalNed;
  t.type_mask = sp.yaw ? type_mask::kPosVelAccelYaw : type_mask::kPosVelAccel;
  const core::Vec3 p = core::enuToNed(sp.position), v = core::enuToNed(sp.velocity),
                   a = core::enuToNed(sp.acceleration);
  t.x = static_cast<float>(p.x()), t.y = static_cast<float>(p.y()), t.z = static_cast<float>(p.z());
  t.vx = static_cast<float>(v.x()), t.vy = static_cast<float>(v.y()),
  t.vz = static_cast<float>(v.z());
  t.afx = static_cast<float>(a.x()), t.afy = static_cast<float>(a.y()),
  t.afz = static_cast<float>(a.z());
  if (sp.yaw) t.yaw = static_cast<float>(core::yawEnuToNed(*sp.yaw));
  send(t);
}

void ArdupilotClient::sendVisionPose(const core::Pose3& pose, double stamp_s) {
  const std::int64_t now = clock_.nowNs();
  while (!vision_times_ns_.empty() && now - vision_times_ns_.front() > 1'000'000'000)
    vision_times_ns_.pop_front();
  // The EKF would take a NaN pose or a stamp running backwards as a reset: never send one.
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite() ||
      !std::isfinite(stamp_s) || (last_vision_ && stamp_s < last_vision_->second)) {
    ++link_stats_.vision_rejected;
    return;
  }
  const core::Vec3 p = core::enuToNed(pose.position);
  const core::Quat q = core::orientationEnuFluToNedFrd(pose.orientation.normalized());
  const std::uint64_t usec =
      stamp_s > 0 ? static_cast<std::uint64_t>(std::llround(stamp_s * 1e6)) : 0;
  bool sent = false;
  if (cfg_.vision_message == VisionMessage::kVisionPositionEstimate) {
    const core::Vec3 rpy = core::rpyOf(q);
    VisionPositionEstimate v;
    v.usec = usec;
    v.x = static_cast<float>(p.x()), v.y = static_cast<float>(p.y());
    v.z = static_cast<float>(p.z());
    v.roll = static_cast<float>(rpy.x()), v.pitch = static_cast<float>(rpy.y());
    v.yaw = static_cast<float>(rpy.z());
    v.covariance[0] = std::numeric_limits<float>::quiet_NaN();  // unknown covariance
    sent = send(v, cfg_.vision_compid);
  } else {
    Odometry o;
    o.time_usec = usec;
    o.frame_id = mav_frame::kLocalFrd;
    o.child_frame_id = mav_frame::kBodyFrd;
    o.x = static_cast<float>(p.x()), o.y = static_cast<float>(p.y());
    o.z = static_cast<float>(p.z());
    o.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
           static_cast<float>(q.z())};
    // Body-frame velocity by differencing consecutive poses (NaN when unknown).
    core::Vec3 v_body = core::Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    if (last_vision_ && stamp_s > last_vision_->second) {
      const core::Vec3 v_ned =
          (p - core::enuToNed(last_vision_->first.position)) / (stamp_s - last_vision_->second);
      v_body = q.conjugate() * v_ned;
    }
    o.vx = static_cast<float>(v_body.x()), o.vy = static_cast<float>(v_body.y());
    o.vz = static_cast<float>(v_body.z());
    o.pose_covariance[0] = std::numeric_limits<float>::quiet_NaN();
    o.velocity_covariance[0] = std::numeric_limits<float>::quiet_NaN();
    sent = send(o, cfg_.vision_compid);
  }
  if (sent) {
    ++link_stats_.vision_frames_sent;
    vision_times_ns_.push_back(now);
  }
  last_vision_ = {pose, stamp_s};
}

double ArdupilotClient::visionRateHz() const {
  return static_cast<double>(vision_times_ns_.size());
}

}  // namespace morphnav::drivers::mavlink
