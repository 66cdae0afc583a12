#pragma once
// Host side of the MCU serial link: robot::BaseController over any drivers::ByteStream (a
// serial port on the robot, a pty to the simulated MCU in tests). Non-blocking: update() reads
// what has arrived, decodes it and runs the timers; time comes only from the core::Clock.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "core/clock.hpp"
#include "drivers/mcu/firmware/frame.hpp"
#include "drivers/transport/byte_stream.hpp"
#include "robot/base_controller.hpp"
#include "robot/robot_profile.hpp"

namespace morphnav::drivers::mcu {

/// Host-side bits in BaseStatus::fault_bits, above the MCU's 16 (protocol.hpp fault::).
inline constexpr std::uint32_t kFaultLinkLost = 1u << 16;
inline constexpr std::uint32_t kFaultConfigurationUnknown = 1u << 17;

struct McuLinkConfig {
  double wheel_radius = 0.125;  ///< m
  double track_width = 0.30;    ///< m, left-right wheel distance
  std::uint32_t counts_per_rev = kDefaultCountsPerRev;
  double link_timeout_s = 0.5;        ///< no valid status for this long -> disconnected
  double heartbeat_period_s = 0.2;    ///< host -> MCU heartbeat
  double morph_ack_timeout_s = 0.25;  ///< per attempt
  int morph_retries = 3;              ///< retransmissions after the first attempt
  double morph_timeout_s = 12.0;      ///< from acknowledgement to completion report
  std::size_t tx_queue_limit = 4096;  ///< bytes queued while the link is full

  /// Wheel radius and track width from the profile; everything else default.
  static McuLinkConfig fromProfile(const robot::RobotProfile& profile);
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

struct McuLinkStats {
  DecoderStats decoder;  ///< frames ok, CRC / COBS / length / version errors, resyncs
  std::uint64_t bytes_rx = 0;
  std::uint64_t bytes_tx = 0;
  std::uint32_t frames_tx = 0;
  std::uint32_t frames_tx_dropped = 0;  ///< whole frames dropped: tx queue full
  std::uint32_t sequence_gaps = 0;      ///< gap events in the MCU's sequence numbers
  std::uint32_t frames_lost = 0;        ///< frames missing in those gaps
  std::uint32_t bad_payloads = 0;       ///< unknown type or short payload
  std::uint32_t status_rx = 0;
  std::uint32_t link_losses = 0;
  std::uint32_t mcu_rx_errors = 0;  ///< frames the MCU rejected (from its status)
};

class McuBaseController final : public robot::BaseController {
 public:
  McuBaseController(ByteStream& stream, const core::Clock& clock,
                    const McuLinkConfig& config = McuLinkConfig{});

  void update() override;
  const robot::BaseStatus& status() const override { return status_; }
  void setWheelVelocities(const robot::WheelSpeeds& rad_per_s) override;
  void setJointTargets(const robot::JointAngles& rad) override;
  robot::CommandTicket morphTo(robot::LocomotionMode target) override;
  robot::CommandStatus commandStatus(robot::CommandTicket ticket) const override;

  const McuLinkStats& stats() const { return stats_; }
  const McuLinkConfig& config() const { return config_; }
  /// The last status exactly as received (raw fixed point), if any.
  const std::optional<StatusMsg>& lastStatus() const { return last_status_; }
  void resetOdometry(const core::Pose2& pose = {});

 private:
  struct PendingMorph {
    robot::CommandTicket ticket = 0;
    std::uint8_t id = 0;
    Configuration target = Configuration::kUnknown;
    bool acked = false;
    std::int64_t sent_ns = 0;
    std::int64_t acked_ns = 0;
    int retries_left = 0;
  };

  void readStream();
  void handle(const Packet& p);
  void onStatus(const StatusMsg& s);
  void onAck(const MorphAckMsg& m);
  void onDone(const MorphDoneMsg& m);
  void runTimers();
  void finishMorph(robot::CommandState state, std::string detail);
  void setTicket(robot::CommandTicket t, robot::CommandState state, std::string detail);
  template <class Msg>
  void send(const Msg& m);
  void flush();

  ByteStream& stream_;
  const core::Clock& clock_;
  McuLinkConfig config_;
  FrameDecoder decoder_;
  SequenceTracker rx_seq_;
  std::uint8_t tx_seq_ = 0;
  std::vector<std::uint8_t> tx_queue_;
  McuLinkStats stats_;
  robot::BaseStatus status_;
  std::optional<StatusMsg> last_status_;
  // Integer nanoseconds, so that timeouts expire on exactly the step they should.
  std::int64_t link_timeout_ns_ = 0, heartbeat_ns_ = 0, ack_timeout_ns_ = 0, morph_timeout_ns_ = 0;
  std::int64_t last_status_rx_ns_ = 0;
  std::optional<std::int64_t> last_heartbeat_ns_;

  std::optional<PendingMorph> morph_;
  std::uint8_t next_morph_id_ = 1;
  robot::CommandTicket next_ticket_ = 1;
  std::map<robot::CommandTicket, robot::CommandStatus> tickets_;
};

}  // namespace morphnav::drivers::mcu
