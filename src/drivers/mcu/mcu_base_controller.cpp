#include "drivers/mcu/mcu_base_controller.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/geometry.hpp"
#include "drivers/mcu/scaling.hpp"

namespace morphnav::drivers::mcu {
namespace {

constexpr std::size_t kTicketHistory = 256;

Configuration toWire(robot::LocomotionMode m) {
  switch (m) {
    case robot::LocomotionMode::kGround:
      return Configuration::kUgv;
    case robot::LocomotionMode::kAir:
      return Configuration::kUas;
    case robot::LocomotionMode::kMip:
      return Configuration::kMip;
  }
  return Configuration::kUnknown;
}

std::optional<robot::LocomotionMode> fromWire(Configuration c) {
  switch (c) {
    case Configuration::kUgv:
      return robot::LocomotionMode::kGround;
    case Configuration::kUas:
      return robot::LocomotionMode::kAir;
    case Configuration::kMip:
      return robot::LocomotionMode::kMip;
    default:
      return std::nullopt;
  }
}

std::string configName(Configuration c) {
  const auto m = fromWire(c);
  return m ? std::string(robot::configurationName(*m)) : "unknown";
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("McuLinkConfig: ") + what);
}

}  // namespace

McuLinkConfig McuLinkConfig::fromProfile(const robot::RobotProfile& profile) {
  McuLinkConfig c;
  c.wheel_radius = 0.5 * profile.wheel_diameter;
  c.track_width = profile.ground.track_width;
  return c;
}

void McuLinkConfig::validate() const {
  require(wheel_radius > 0.0 && std::isfinite(wheel_radius), "wheel_radius must be > 0 m");
  require(track_width > 0.0 && std::isfinite(track_width), "track_width must be > 0 m");
  require(counts_per_rev > 0, "counts_per_rev must be > 0");
  require(link_timeout_s > 0.0, "link_timeout_s must be > 0 s");
  require(heartbeat_period_s > 0.0, "heartbeat_period_s must be > 0 s");
  require(morph_ack_timeout_s > 0.0, "morph_ack_timeout_s must be > 0 s");
  require(morph_retries >= 0, "morph_retries must be >= 0");
  require(morph_timeout_s > 0.0, "morph_timeout_s must be > 0 s");
  require(tx_queue_limit >= kMaxFrame, "tx_queue_limit must hold at least one frame");
}

McuBaseController::McuBaseController(ByteStream& stream, const core::Clock& clock,
                                     const McuLinkConfig& config)
    : stream_(stream), clock_(clock), config_(config) {
  config_.validate();
  link_timeout_ns_ = core::secondsToNs(config_.link_timeout_s);
  heartbeat_ns_ = core::secondsToNs(config_.heartbeat_period_s);
  ack_timeout_ns_ = core::secondsToNs(config_.morph_ack_timeout_s);
  morph_timeout_ns_ = core::secondsToNs(config_.morph_timeout_s);
  status_.fault_bits = kFaultLinkLost;
}

void McuBaseController::update() {
  flush();
  readStream();
  runTimers();
  const std::int64_t now = clock_.nowNs();
  if (!last_heartbeat_ns_ || now - *last_heartbeat_ns_ >= heartbeat_ns_) {
    last_heartbeat_ns_ = now;
    send(HeartbeatMsg{static_cast<std::uint32_t>(now / 1'000'000)});
  }
}

void McuBaseController::readStream() {
  std::array<std::uint8_t, 512> buf;
  // Bounded so that a babbling link cannot keep update() from returning.
  for (int round = 0; round < 64; ++round) {
    const std::size_t n = stream_.read(buf);
    if (n == 0) break;
    stats_.bytes_rx += n;
    for (std::size_t i = 0; i < n; ++i) {
      if (decoder_.push(buf[i]) == FrameDecoder::Result::kPacket) handle(decoder_.packet());
    }
  }
  stats_.decoder = decoder_.stats();
}

void McuBaseController::handle(const Packet& p) {
  if (rx_seq_.observe(p.seq) != 0) {
    stats_.sequence_gaps = rx_seq_.gaps();
    stats_.frames_lost = rx_seq_.lost();
  }
  bool ok = false;
  switch (p.type) {
    case MsgType::kStatus: {
      StatusMsg m;
      if ((ok = decode(p.payload, p.payload_size, m))) onStatus(m);
      break;
    }
    case MsgType::kMorphAck: {
      MorphAckMsg m;
      if ((ok = decode(p.payload, p.payload_size, m))) onAck(m);
      break;
    }
    case MsgType::kMorphDone: {
      MorphDoneMsg m;
      if ((ok = decode(p.payload, p.payload_size, m))) onDone(m);
      break;
    }
    case MsgType::kHeartbeat: {
      HeartbeatMsg m;
      ok = decode(p.payload, p.payload_size, m);
      break;
    }
    default:
      break;  // unknown type: ignored and counted (versioning rule)
  }
  if (!ok) ++stats_.bad_payloads;
}

void McuBaseController::onStatus(const StatusMsg& s) {
  ++stats_.status_rx;
  stats_.mcu_rx_errors = s.rx_errors;
  // Odometry from encoder deltas over the MCU's own time base. A first status, or MCU time going
  // backwards (reboot: encoders restart), only sets the baseline.
  if (last_status_ && static_cast<std::int32_t>(s.time_ms - last_status_->time_ms) > 0) {
    const double dt = static_cast<double>(s.time_ms - last_status_->time_ms) * 1e-3;
    const double rad_per_count = 2.0 * std::numbers::pi / config_.counts_per_rev;
    std::array<double, kWheels> dist{};
    for (int w = 0; w < kWheels; ++w) {
      const auto delta =
          static_cast<std::int32_t>(static_cast<std::uint32_t>(s.encoder[w]) -
                                    static_cast<std::uint32_t>(last_status_->encoder[w]));
      const double angle = delta * rad_per_count;
      status_.wheel_speeds[w] = angle / dt;
      dist[w] = angle * config_.wheel_radius;
    }
    const double left = 0.5 * (dist[0] + dist[2]);
    const double right = 0.5 * (dist[1] + dist[3]);
    const double ds = 0.5 * (left + right);
    const double dyaw = (right - left) / config_.track_width;
    auto& pose = status_.odometry.pose;
    const double mid =
        pose.yaw + 0.5 * dyaw;  // midpoint rule: exact for constant curvature in the limit
    pose.x += ds * std::cos(mid);
    pose.y += ds * std::sin(mid);
    pose.yaw = core::wrapAngle(pose.yaw + dyaw);
    status_.odometry.linear = ds / dt;
    status_.odometry.angular = dyaw / dt;
  } else {
    status_.wheel_speeds = {};
    status_.odometry.linear = status_.odometry.angular = 0.0;
  }
  last_status_ = s;
  last_status_rx_ns_ = clock_.nowNs();
  status_.last_status_s = clock_.now();
  status_.connected = true;
  for (int j = 0; j < kJoints; ++j)
    status_.joints[j] = s.joint_angle[j] * kJointAngleScale;
  status_.battery_voltage = s.battery_mv * kVoltageScale;
  status_.battery_current = s.battery_current * kCurrentScale;
  status_.morphing = s.morph_state == MorphState::kMorphing;
  std::uint32_t faults = s.faults;
  if (const auto mode = fromWire(s.configuration)) {
    status_.configuration = *mode;
  } else {
    faults |= kFaultConfigurationUnknown;  // keep the last known configuration
  }
  status_.fault_bits = faults;
}

void McuBaseController::onAck(const MorphAckMsg& m) {
  if (!morph_ || m.command_id != morph_->id) return;  // stale or duplicate
  switch (m.result) {
    case MorphResult::kAccepted:
      if (!morph_->acked) {
        morph_->acked = true;
        morph_->acked_ns = clock_.nowNs();
      }
      return;
    case MorphResult::kBusy:
      return finishMorph(robot::CommandState::kRejected, "MCU busy with another morph");
    case MorphResult::kInvalidTarget:
      return finishMorph(robot::CommandState::kRejected,
                         "MCU does not support configuration " + configName(morph_->target));
    default:
      return finishMorph(
          robot::CommandState::kRejected,
          "MCU refused the morph (result " + std::to_string(static_cast<int>(m.result)) + ")");
  }
}

void McuBaseController::onDone(const MorphDoneMsg& m) {
  if (!morph_ || m.command_id != morph_->id) return;
  if (m.result == MorphResult::kAccepted && m.configuration == morph_->target) {
    finishMorph(robot::CommandState::kAccepted, "reached " + configName(m.configuration));
  } else {
    finishMorph(robot::CommandState::kRejected,
                "morph to " + configName(morph_->target) +
                    " did not complete on the MCU (joints did not reach the pose in time)");
  }
}

void McuBaseController::runTimers() {
  const std::int64_t now = clock_.nowNs();
  if (status_.connected && now - last_status_rx_ns_ >= link_timeout_ns_) {
    status_.connected = false;
    status_.fault_bits |= kFaultLinkLost;
    ++stats_.link_losses;
  }
  if (!morph_) return;
  if (!morph_->acked && now - morph_->sent_ns >= ack_timeout_ns_) {
    if (morph_->retries_left > 0) {
      --morph_->retries_left;
      morph_->sent_ns = now;
      send(MorphCommandMsg{morph_->id, morph_->target});
    } else {
      finishMorph(robot::CommandState::kTimedOut, "no acknowledgement from the MCU after " +
                                                      std::to_string(config_.morph_retries + 1) +
                                                      " attempts");
    }
  } else if (morph_->acked && now - morph_->acked_ns >= morph_timeout_ns_) {
    finishMorph(robot::CommandState::kTimedOut, "no completion report within " +
                                                    seconds(config_.morph_timeout_s) +
                                                    " of the acknowledgement");
  }
}

void McuBaseController::setWheelVelocities(const robot::WheelSpeeds& rad_per_s) {
  WheelSpeedsMsg m{};
  for (int w = 0; w < kWheels; ++w)
    m.mrad_s[w] = toFixed16(rad_per_s[w], kWheelSpeedScale);
  send(m);
}

void McuBaseController::setJointTargets(const robot::JointAngles& rad) {
  JointTargetsMsg m{};
  for (int j = 0; j < kJoints; ++j)
    m.angle[j] = toFixed16(rad[j], kJointAngleScale);
  send(m);
}

robot::CommandTicket McuBaseController::morphTo(robot::LocomotionMode target) {
  const robot::CommandTicket ticket = next_ticket_++;
  if (morph_) {
    setTicket(ticket, robot::CommandState::kRejected,
              "morph ticket " + std::to_string(morph_->ticket) + " is still in progress");
    return ticket;
  }
  PendingMorph p;
  p.ticket = ticket;
  p.id = next_morph_id_++;
  if (next_morph_id_ == 0) next_morph_id_ = 1;  // 0 is what a fresh MCU reports
  p.target = toWire(target);
  p.sent_ns = clock_.nowNs();
  p.retries_left = config_.morph_retries;
  morph_ = p;
  setTicket(ticket, robot::CommandState::kPending, "waiting for acknowledgement");
  send(MorphCommandMsg{p.id, p.target});
  return ticket;
}

robot::CommandStatus McuBaseController::commandStatus(robot::CommandTicket ticket) const {
  const auto it = tickets_.find(ticket);
  if (it == tickets_.end()) return {robot::CommandState::kUnknown, "no such ticket"};
  return it->second;
}

void McuBaseController::resetOdometry(const core::Pose2& pose) {
  status_.odometry.pose = pose;
}

void McuBaseController::finishMorph(robot::CommandState state, std::string detail) {
  setTicket(morph_->ticket, state, std::move(detail));
  morph_.reset();
}

void McuBaseController::setTicket(robot::CommandTicket t, robot::CommandState state,
                                  std::string detail) {
  tickets_[t] = robot::CommandStatus{state, std::move(detail)};
  while (tickets_.size() > kTicketHistory)
    tickets_.erase(tickets_.begin());
}

template <class Msg>
void McuBaseController::send(const Msg& m) {
  std::array<std::uint8_t, kMaxFrame> frame;
  const std::size_t n = encodeFrame(m, tx_seq_++, frame.data(), frame.size());
  if (tx_queue_.size() + n > config_.tx_queue_limit) {
    ++stats_.frames_tx_dropped;  // whole frames only: never a torn frame on the wire
    return;
  }
  tx_queue_.insert(tx_queue_.end(), frame.begin(), frame.begin() + static_cast<long>(n));
  ++stats_.frames_tx;
  flush();
}

void McuBaseController::flush() {
  if (tx_queue_.empty()) return;
  const std::size_t n = stream_.write(tx_queue_);
  stats_.bytes_tx += n;
  tx_queue_.erase(tx_queue_.begin(), tx_queue_.begin() + static_cast<long>(n));
}

}  // namespace morphnav::drivers::mcu
