#pragma once
// ArduCopter guided-mode client: the real robot::FlightController. Non-blocking: update() reads
// the link, sends the 1 Hz heartbeat and due commands, and advances timeouts; all time comes
// from a core::Clock. Positions are ENU outside and LOCAL_NED on the wire; the conversion
// (core/frames.hpp) happens in this class only.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "core/clock.hpp"
#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/parser.hpp"
#include "drivers/transport/byte_stream.hpp"
#include "robot/flight_controller.hpp"

namespace morphnav::drivers::mavlink {

struct StreamRequest {
  std::uint32_t msgid = 0;
  double rate_hz = 0.0;
};

struct GeoOrigin {
  std::int32_t latitude_e7 = 0;
  std::int32_t longitude_e7 = 0;
  std::int32_t altitude_mm = 0;
};

enum class VisionMessage { kVisionPositionEstimate, kOdometry };

struct ClientConfig {
  std::uint8_t sysid = 1;     ///< same system id as the vehicle (ArduPilot convention)
  std::uint8_t compid = 191;  ///< MAV_COMP_ID_ONBOARD_COMPUTER
  double heartbeat_period_s = 1.0;
  double link_timeout_s = 3.0;     ///< no autopilot heartbeat for this long = link lost
  double command_timeout_s = 1.5;  ///< per attempt, waiting for COMMAND_ACK
  int command_retries = 2;         ///< resends after the first attempt
  std::vector<StreamRequest> streams = {{32, 10.0},
                                        {30, 10.0},
                                        {245, 2.0},
                                        {147, 1.0},
                                        {193, 2.0}};  // LOCAL_POSITION_NED, ATTITUDE, ...
  /// FlightState::position is dropped when LOCAL_POSITION_NED is this old (ArduPilot stops
  /// sending it without a position estimate) or EKF_STATUS_REPORT says no position; 0 = never.
  double position_timeout_s = 1.0;
  VisionMessage vision_message = VisionMessage::kVisionPositionEstimate;
  std::uint8_t vision_compid = 197;     ///< MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY
  std::optional<GeoOrigin> ekf_origin;  ///< sent once per connection when set (no-GPS flight)
  std::optional<SigningKey> signing_key;
  std::uint8_t signing_link_id = 0;
  /// Signing timestamp (10 us since 2015-01-01) at clock time 0; the app sets it from UTC.
  std::uint64_t signing_timestamp_at_clock_zero = 0;
  std::size_t max_read_bytes_per_update = 64 * 1024;
};

/// What the client put on the link (ParserStats counts what it read).
struct LinkStats {
  std::uint64_t frames_sent = 0;          ///< accepted whole by the transport
  std::uint64_t frames_write_failed = 0;  ///< refused or cut short by the transport
  std::uint64_t vision_frames_sent = 0;   ///< VISION_POSITION_ESTIMATE / ODOMETRY accepted
  std::uint64_t vision_rejected = 0;      ///< poses not sent: non-finite or stamp going back
};

class ArdupilotClient final : public robot::FlightController {
 public:
  ArdupilotClient(ByteStream& link, const core::Clock& clock, ClientConfig config = {});

  void update() override;
  const robot::FlightState& state() const override { return state_; }
  std::vector<robot::FlightEvent> takeEvents() override;

  robot::CommandTicket setGuided() override;
  robot::CommandTicket setLandMode() override;
  robot::CommandTicket arm() override;
  robot::CommandTicket disarm() override;
  robot::CommandTicket takeoff(double altitude_m) override;
  robot::CommandTicket land() override;
  robot::CommandStatus commandStatus(robot::CommandTicket ticket) const override;

  void goTo(const core::Vec3& position, std::optional<double> yaw) override;
  /// SET_POSITION_TARGET_LOCAL_NED with position, velocity and acceleration (type_mask 0x0C00,
  /// 0x0800 with a yaw), ENU -> NED here.
  void followSetpoint(const robot::GuidedSetpoint& setpoint) override;
  /// VISION_POSITION_ESTIMATE (or ODOMETRY): usec = stamp_s (capture time, clock seconds) in
  /// µs, pose ENU/FLU -> LOCAL_NED/FRD, covariance unknown (NaN first element).
  void sendVisionPose(const core::Pose3& pose, double stamp_s) override;

  /// Vision frames actually sent over the last second of clock time (the EKF wants >= 4 Hz).
  double visionRateHz() const;
  const LinkStats& linkStats() const { return link_stats_; }
  /// Latest EKF_STATUS_REPORT flags (ekf_flag::*), if one arrived.
  std::optional<std::uint16_t> ekfFlags() const { return ekf_flags_; }
  const ParserStats& parserStats() const { return parser_.stats(); }
  std::uint8_t targetSystem() const { return target_sysid_; }
  std::uint8_t targetComponent() const { return target_compid_; }
  bool originAcknowledged() const { return origin_acked_; }

 private:
  struct PendingCommand {
    robot::CommandTicket ticket = 0;  ///< 0: internal (stream requests)
    CommandLong msg;
    int attempts = 0;
    bool urgent = false;  ///< sent even while no autopilot heartbeat is heard (LAND)
    std::int64_t created_ns = 0;
    std::int64_t deadline_ns = 0;
  };

  robot::CommandTicket enqueue(std::uint16_t command, std::array<float, 7> params,
                               bool internal = false, bool urgent = false);
  void handle(const Message& m);
  void onHeartbeat(const Message& m, const Heartbeat& hb);
  void onAck(const CommandAck& ack);
  void finishFront(robot::CommandState state, const std::string& detail);
  void serviceCommands();
  void onConnected();
  template <class M>
  bool send(const M& msg, std::uint8_t compid = 0);
  bool ekfHasPosition() const;
  void event(robot::FlightEventType type, std::string text);
  std::uint64_t signingTimestamp() const;
  std::uint32_t bootMs() const;

  ByteStream& link_;
  const core::Clock& clock_;
  ClientConfig cfg_;
  FrameEncoder encoder_;
  FrameEncoder vision_encoder_;
  Parser parser_;
  robot::FlightState state_;
  std::vector<robot::FlightEvent> events_;
  std::int64_t start_ns_;
  std::int64_t next_heartbeat_ns_;
  std::int64_t last_heartbeat_ns_ = 0;
  bool have_target_ = false;
  std::uint8_t target_sysid_ = 0;
  std::uint8_t target_compid_ = 0;
  std::deque<PendingCommand> queue_;
  std::map<robot::CommandTicket, robot::CommandStatus> status_;
  robot::CommandTicket next_ticket_ = 1;
  bool origin_acked_ = false;
  int origin_sends_ = 0;
  std::int64_t next_origin_ns_ = 0;
  std::deque<std::int64_t> vision_times_ns_;
  std::optional<std::pair<core::Pose3, double>> last_vision_;
  LinkStats link_stats_;
  std::optional<std::uint16_t> ekf_flags_;
  std::int64_t last_local_position_ns_ = 0;
};

}  // namespace morphnav::drivers::mavlink
