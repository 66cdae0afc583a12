#pragma once
// The MCU firmware core: decodes host frames, drives wheels and joints through McuHardware,
// runs the wheel watchdog and the morph sequencer, and sends status / heartbeat / morph reports.
// Fixed buffers only; no heap, exceptions or RTTI. Call receive() with serial bytes and tick()
// from the main loop (the Due calls it every loop iteration, the simulator every step).

#include "drivers/mcu/firmware/frame.hpp"
#include "drivers/mcu/firmware/mcu_hardware.hpp"

namespace morphnav::drivers::mcu {

struct McuConfig {
  uint32_t wheel_watchdog_ms = kWheelWatchdogMs;
  uint32_t status_period_ms = kStatusPeriodMs;
  uint32_t heartbeat_period_ms = kHeartbeatPeriodMs;
  uint32_t host_silent_ms = kHostSilentMs;
  uint32_t morph_timeout_ms = 10000;
  /// Time over which the morph sequencer moves the joints to each configuration's pose
  /// (index = Configuration value): the targets are ramped linearly from where the joints are,
  /// so a morph takes the robot profile's morph time. 0: every target at once (the servos then
  /// move at their own rate).
  uint32_t morph_time_ms[3] = {0, 0, 0};
  int16_t morph_tolerance = 200;    ///< 0.1 mrad: a joint within 0.02 rad of its pose is there
  int16_t max_wheel_speed = 30000;  ///< mrad/s; commands are clamped to +-this
  int16_t joint_min[kJoints] = {-31416, -31416, -31416, -31416, -31416, -31416, -31416, -31416};
  int16_t joint_max[kJoints] = {31416, 31416, 31416, 31416, 31416, 31416, 31416, 31416};
  /// Joint pose of each configuration (index = Configuration value), 0.1 mrad. Joint 2k is leg
  /// k's abduction, 2k+1 its swing (legs FL FR RL RR). UGV: all zero; UAS: left legs abducted
  /// +pi/2, right legs -pi/2 (shrouds face up), as sim::jointConfiguration(). MIP has no pose
  /// yet. Replace with the servo calibration of the robot.
  int16_t pose[3][kJoints] = {{0, 0, 0, 0, 0, 0, 0, 0},
                              {15708, 0, -15708, 0, 15708, 0, -15708, 0},
                              {0, 0, 0, 0, 0, 0, 0, 0}};
  bool morph_supported[3] = {true, true, false};
};

class McuCore {
 public:
  explicit McuCore(McuHardware& hw, const McuConfig& config = McuConfig{});

  /// Stops the wheels, holds the joints where they are and infers the configuration from them.
  void begin();
  void receive(const uint8_t* data, size_t n);
  /// Watchdog, morph progress, periodic status and heartbeat.
  void tick();

  Configuration configuration() const { return configuration_; }
  MorphState morphState() const { return morph_state_; }
  bool wheelsStopped() const { return wheels_stopped_; }
  uint16_t faults() const;
  const DecoderStats& rxStats() const { return decoder_.stats(); }
  uint32_t rxSequenceGaps() const { return rx_seq_.gaps(); }
  uint32_t rxRejected() const { return decoder_.stats().rejected() + bad_payloads_; }
  uint32_t txDropped() const { return tx_dropped_; }

 private:
  void handle(const Packet& p, uint32_t now);
  void onWheels(const WheelSpeedsMsg& m, uint32_t now);
  void onJoints(const JointTargetsMsg& m);
  void onMorph(const MorphCommandMsg& m, uint32_t now);
  void stopWheels();
  bool atPose(int config);
  void sendStatus(uint32_t now);
  void sendMorphDone(MorphResult r);
  template <class Msg>
  void send(const Msg& m);

  McuHardware& hw_;
  McuConfig cfg_;
  FrameDecoder decoder_;
  SequenceTracker rx_seq_;
  uint8_t tx_seq_ = 0;
  uint32_t tx_dropped_ = 0;
  uint32_t bad_payloads_ = 0;  ///< unknown type or short payload

  bool wheel_cmd_valid_ = false;
  bool wheels_stopped_ = true;
  uint32_t last_wheel_cmd_ms_ = 0;
  bool host_seen_ = false;
  uint32_t last_host_ms_ = 0;
  uint32_t last_status_ms_ = 0;
  uint32_t last_heartbeat_ms_ = 0;
  bool joint_clamped_ = false;
  uint32_t rx_rejected_at_status_ = 0;

  Configuration configuration_ = Configuration::kUnknown;
  MorphState morph_state_ = MorphState::kIdle;
  Configuration morph_target_ = Configuration::kUnknown;
  uint8_t morph_id_ = 0;
  bool morph_id_valid_ = false;
  MorphResult last_done_ = MorphResult::kAccepted;
  bool done_sent_ = false;
  uint32_t morph_start_ms_ = 0;
  int16_t morph_from_[kJoints] = {};  ///< joint angles when the running morph started
  /// The ramped targets of the running morph at `now`.
  void rampMorph(uint32_t now);
};

}  // namespace morphnav::drivers::mcu
