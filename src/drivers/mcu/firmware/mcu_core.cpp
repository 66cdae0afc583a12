#include "drivers/mcu/firmware/mcu_core.hpp"

namespace morphnav::drivers::mcu {
namespace {

int16_t clamp16(int16_t v, int16_t lo, int16_t hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

int absDiff(int16_t a, int16_t b) {
  const int d = static_cast<int>(a) - static_cast<int>(b);
  return d < 0 ? -d : d;
}

}  // namespace

McuCore::McuCore(McuHardware& hw, const McuConfig& config) : hw_(hw), cfg_(config) {}

void McuCore::begin() {
  const uint32_t now = hw_.millis();
  stopWheels();
  for (int j = 0; j < kJoints; ++j)
    hw_.setJointTarget(j, hw_.jointAngle(j));  // hold, do not jump
  configuration_ = Configuration::kUnknown;
  for (int c = 0; c < 3; ++c) {
    if (cfg_.morph_supported[c] && atPose(c)) {
      configuration_ = static_cast<Configuration>(c);
      break;
    }
  }
  last_status_ms_ = now - cfg_.status_period_ms;  // first status on the first tick
  last_heartbeat_ms_ = now - cfg_.heartbeat_period_ms;
}

void McuCore::receive(const uint8_t* data, size_t n) {
  const uint32_t now = hw_.millis();
  for (size_t i = 0; i < n; ++i) {
    if (decoder_.push(data[i]) == FrameDecoder::Result::kPacket) handle(decoder_.packet(), now);
  }
}

void McuCore::handle(const Packet& p, uint32_t now) {
  rx_seq_.observe(p.seq);
  host_seen_ = true;
  last_host_ms_ = now;
  bool ok = false;
  switch (p.type) {
    case MsgType::kWheelSpeeds: {
      WheelSpeedsMsg m;
      if ((ok = decode(p.payload, p.payload_size, m))) onWheels(m, now);
      break;
    }
    case MsgType::kJointTargets: {
      JointTargetsMsg m;
      if ((ok = decode(p.payload, p.payload_size, m))) onJoints(m);
      break;
    }
    case MsgType::kMorphCommand: {
      MorphCommandMsg m;
      if ((ok = decode(p.payload, p.payload_size, m))) onMorph(m, now);
      break;
    }
    case MsgType::kHeartbeat: {
      HeartbeatMsg m;
      ok = decode(p.payload, p.payload_size, m);  // liveness only
      break;
    }
    default:
      break;  // unknown or MCU->host type: ignored (versioning rule), counted
  }
  if (!ok) ++bad_payloads_;
}

void McuCore::onWheels(const WheelSpeedsMsg& m, uint32_t now) {
  wheel_cmd_valid_ = true;
  last_wheel_cmd_ms_ = now;
  if (morph_state_ == MorphState::kMorphing) return;  // wheels stay stopped while morphing
  const int16_t lim = cfg_.max_wheel_speed;
  for (int w = 0; w < kWheels; ++w)
    hw_.setWheelSpeed(w, clamp16(m.mrad_s[w], static_cast<int16_t>(-lim), lim));
  wheels_stopped_ = false;
}

void McuCore::onJoints(const JointTargetsMsg& m) {
  if (morph_state_ == MorphState::kMorphing) return;  // the sequencer owns the joints
  joint_clamped_ = false;
  for (int j = 0; j < kJoints; ++j) {
    const int16_t t = clamp16(m.angle[j], cfg_.joint_min[j], cfg_.joint_max[j]);
    joint_clamped_ = joint_clamped_ || t != m.angle[j];
    hw_.setJointTarget(j, t);
  }
}

void McuCore::onMorph(const MorphCommandMsg& m, uint32_t now) {
  const bool same_id = morph_id_valid_ && m.command_id == morph_id_;
  if (morph_state_ == MorphState::kMorphing) {
    // A retransmission of the running command is re-acknowledged; anything else is refused.
    send(MorphAckMsg{m.command_id, same_id ? MorphResult::kAccepted : MorphResult::kBusy});
    return;
  }
  if (same_id && done_sent_) {  // retransmission of a finished command: repeat both reports
    send(MorphAckMsg{m.command_id, MorphResult::kAccepted});
    sendMorphDone(last_done_);
    return;
  }
  const auto target = static_cast<uint8_t>(m.target);
  if (target > 2 || !cfg_.morph_supported[target]) {
    send(MorphAckMsg{m.command_id, MorphResult::kInvalidTarget});
    return;
  }
  morph_id_ = m.command_id;
  morph_id_valid_ = true;
  morph_target_ = m.target;
  done_sent_ = false;
  send(MorphAckMsg{m.command_id, MorphResult::kAccepted});
  if (configuration_ == m.target && atPose(target)) {
    sendMorphDone(MorphResult::kAccepted);
    return;
  }
  stopWheels();
  for (int j = 0; j < kJoints; ++j)
    morph_from_[j] = hw_.jointAngle(j);
  morph_state_ = MorphState::kMorphing;
  morph_start_ms_ = now;
  rampMorph(now);
}

void McuCore::rampMorph(uint32_t now) {
  const auto target = static_cast<uint8_t>(morph_target_);
  const uint32_t span = cfg_.morph_time_ms[target];
  const uint32_t elapsed = now - morph_start_ms_;
  for (int j = 0; j < kJoints; ++j) {
    const int32_t from = morph_from_[j], to = cfg_.pose[target][j];
    // Integer interpolation (no floating point on the Due): from + (to - from) * e / span.
    const int32_t t = span == 0 || elapsed >= span
                          ? to
                          : from + static_cast<int32_t>((static_cast<int64_t>(to - from) *
                                                         static_cast<int64_t>(elapsed)) /
                                                        static_cast<int64_t>(span));
    hw_.setJointTarget(j, static_cast<int16_t>(t));
  }
}

void McuCore::stopWheels() {
  for (int w = 0; w < kWheels; ++w)
    hw_.setWheelSpeed(w, 0);
  wheels_stopped_ = true;
}

bool McuCore::atPose(int config) {
  for (int j = 0; j < kJoints; ++j) {
    if (absDiff(hw_.jointAngle(j), cfg_.pose[config][j]) > cfg_.morph_tolerance) return false;
  }
  return true;
}

void McuCore::sendMorphDone(MorphResult r) {
  last_done_ = r;
  done_sent_ = true;
  send(MorphDoneMsg{morph_id_, r, configuration_});
}

void McuCore::tick() {
  const uint32_t now = hw_.millis();
  if (wheel_cmd_valid_ && now - last_wheel_cmd_ms_ >= cfg_.wheel_watchdog_ms) {
    wheel_cmd_valid_ = false;
    stopWheels();  // joints are not touched: they hold their last target
  }
  if (morph_state_ == MorphState::kMorphing) {
    const auto target = static_cast<uint8_t>(morph_target_);
    rampMorph(now);
    // Done when the ramp has ended (its last targets are the pose) and the joints are there.
    if (now - morph_start_ms_ >= cfg_.morph_time_ms[target] && atPose(target)) {
      configuration_ = morph_target_;
      morph_state_ = MorphState::kIdle;
      sendMorphDone(MorphResult::kAccepted);
    } else if (now - morph_start_ms_ >= cfg_.morph_timeout_ms) {
      configuration_ = Configuration::kUnknown;  // joints hold wherever they stopped
      morph_state_ = MorphState::kFailed;
      sendMorphDone(MorphResult::kFault);
    }
  }
  if (now - last_status_ms_ >= cfg_.status_period_ms) {
    // Fixed rate without drift; after a long stall, restart from now instead of bursting.
    last_status_ms_ += cfg_.status_period_ms;
    if (now - last_status_ms_ >= cfg_.status_period_ms) last_status_ms_ = now;
    sendStatus(now);
  }
  if (now - last_heartbeat_ms_ >= cfg_.heartbeat_period_ms) {
    last_heartbeat_ms_ = now;
    send(HeartbeatMsg{now});
  }
}

uint16_t McuCore::faults() const {
  uint16_t f = 0;
  if (!wheel_cmd_valid_) f |= fault::kWheelWatchdog;
  if (morph_state_ == MorphState::kFailed) f |= fault::kMorphFailed;
  if (joint_clamped_) f |= fault::kJointClamped;
  if (rxRejected() != rx_rejected_at_status_) f |= fault::kRxErrors;
  return f;
}

void McuCore::sendStatus(uint32_t now) {
  StatusMsg s{};
  s.time_ms = now;
  for (int j = 0; j < kJoints; ++j)
    s.joint_angle[j] = hw_.jointAngle(j);
  for (int w = 0; w < kWheels; ++w)
    s.encoder[w] = hw_.encoderCount(w);
  s.battery_mv = hw_.batteryMillivolts();
  s.battery_current = hw_.batteryCurrent();
  s.faults = faults();
  if (!host_seen_ || now - last_host_ms_ >= cfg_.host_silent_ms) s.faults |= fault::kHostSilent;
  s.faults |= static_cast<uint16_t>(hw_.hardwareFaults() << 8);
  s.configuration = configuration_;
  s.morph_state = morph_state_;
  s.morph_command_id = morph_id_;
  s.rx_errors = static_cast<uint16_t>(rxRejected());
  rx_rejected_at_status_ = rxRejected();
  send(s);
}

template <class Msg>
void McuCore::send(const Msg& m) {
  uint8_t frame[kMaxFrame];
  const size_t n = encodeFrame(m, tx_seq_, frame, sizeof frame);
  ++tx_seq_;
  if (n == 0 || hw_.serialWrite(frame, n) != n) ++tx_dropped_;
}

}  // namespace morphnav::drivers::mcu
