#pragma once
// Simulated ArduCopter: a MAVLink peer (normally on loopback UDP) with guided-mode semantics,
// flying an Airframe. It answers like ArduCopter does (COMMAND_ACK results, mode rules, landed
// state, auto-disarm after landing) and streams what SET_MESSAGE_INTERVAL asks for. Driven by
// update() with time from a core::Clock; the airframe is stepped by its owner.
//
// Modelled: DO_SET_MODE / SET_MODE, COMPONENT_ARM_DISARM, NAV_TAKEOFF, NAV_LAND,
// SET_MESSAGE_INTERVAL, REQUEST_MESSAGE, SET_POSITION_TARGET_LOCAL_NED (position fields, frame
// LOCAL_NED), SET_GPS_GLOBAL_ORIGIN, vision input (VISION_POSITION_ESTIMATE / ODOMETRY: counted,
// and fused when `ext_nav` selects ExternalNav, see ext_nav_estimate.hpp), EKF_STATUS_REPORT,
// the EKF failsafe (LAND). Not modelled: velocity/accel set-points, other failsafes,
// parameters, missions.
//
// Fusion: the airframe's own controller flies on (delayed) ground truth, so the FC makes it
// hold where the *estimate* is at the target: it commands target - (est - truth), re-sent when
// that offset moves by more than 1 cm / 0.01 rad.

#include <cstdint>
#include <map>
#include <optional>

#include "core/clock.hpp"
#include "drivers/mavlink/enums.hpp"
#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/parser.hpp"
#include "drivers/transport/byte_stream.hpp"
#include "sim/fc/airframe.hpp"
#include "sim/fc/ext_nav_estimate.hpp"

namespace morphnav::sim::fc {

struct SimFcConfig {
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;
  double heartbeat_period_s = 1.0;
  double takeoff_tolerance_m = 0.1;  ///< takeoff complete this close to the altitude
  double disarm_delay_s = 10.0;      ///< ArduCopter DISARM_DELAY: armed on ground, no takeoff
  std::uint32_t initial_mode = drivers::mavlink::copter_mode::kStabilize;
  /// EK3_SRC1_POSXY / POSZ / YAW: default GPS / baro / compass = ground truth (as before);
  /// ExtNavConfig::externalNav() = 6 / 6 / 6, the vision pose.
  ExtNavConfig ext_nav;
  /// FS_EKF_ACTION = 1: in the air without a position estimate for `ekf_failsafe_s`, LAND.
  bool ekf_failsafe_land = true;
  double ekf_failsafe_s = 1.0;
  /// GUID_TIMEOUT: a target with velocity / acceleration stops (held where it has moved on to)
  /// this long after the last set-point received.
  double guided_timeout_s = 3.0;
};

/// Fault injection for tests.
struct SimFcFaults {
  bool drop_acks = false;  ///< never answer commands (timeouts)
  int drop_next_acks = 0;  ///< drop this many acks, then answer again (retries)
  bool mute = false;       ///< send nothing at all (link loss)
};

class SimArduCopter {
 public:
  SimArduCopter(drivers::ByteStream& link, Airframe& airframe, const core::Clock& clock,
                SimFcConfig config = {});

  void update();

  SimFcFaults& faults() { return faults_; }
  std::uint32_t customMode() const { return mode_; }
  bool armed() const { return airframe_.state().armed; }
  drivers::mavlink::MavLandedState landedState() const { return landed_; }
  /// Requested stream intervals, s (msgid -> period).
  const std::map<std::uint32_t, double>& intervals() const { return intervals_; }
  int visionMessagesReceived() const { return vision_count_; }
  /// The position/yaw estimate the FC flies on and reports (truth when ext_nav is off).
  NavEstimate estimate() const;
  const ExtNavEstimator& extNav() const { return nav_; }
  int acksDropped() const { return acks_dropped_; }
  const drivers::mavlink::ParserStats& parserStats() const { return parser_.stats(); }

 private:
  void handle(const drivers::mavlink::Message& m);
  void onCommand(const drivers::mavlink::CommandLong& c);
  std::uint8_t doSetMode(std::uint32_t mode);
  std::uint8_t doArm(bool arm, bool force);
  std::uint8_t doTakeoff(float altitude_m);
  std::uint8_t doLand();
  std::uint8_t doSetInterval(std::uint32_t msgid, float interval_us);
  void onTarget(const drivers::mavlink::SetPositionTargetLocalNed& t);
  /// GUID_TIMEOUT for a moving target (SimFcConfig::guided_timeout_s).
  void stopStaleMovingTarget();
  void ack(std::uint16_t command, std::uint8_t result);
  void statusText(std::uint8_t severity, const std::string& text);
  bool sendStream(std::uint32_t msgid);
  void updateLandedState();
  void onVision(const drivers::mavlink::Message& m);
  void commandTarget(bool force);
  void updateEkfHealth();
  template <class M>
  void send(const M& m);
  std::uint32_t bootMs() const;

  drivers::ByteStream& link_;
  Airframe& airframe_;
  const core::Clock& clock_;
  SimFcConfig cfg_;
  SimFcFaults faults_;
  drivers::mavlink::FrameEncoder encoder_;
  drivers::mavlink::Parser parser_;
  std::int64_t start_ns_;
  std::int64_t next_heartbeat_ns_;
  std::uint32_t mode_;
  drivers::mavlink::MavLandedState landed_ = drivers::mavlink::MavLandedState::kOnGround;
  double takeoff_target_z_ = 0.0;
  std::optional<std::int64_t> armed_on_ground_since_ns_;
  std::map<std::uint32_t, double> intervals_;
  std::map<std::uint32_t, std::int64_t> next_due_ns_;
  std::optional<drivers::mavlink::GpsGlobalOrigin> origin_;
  std::optional<drivers::mavlink::PositionTargetLocalNed> last_target_;
  std::uint8_t gcs_sysid_ = 0;
  std::uint8_t gcs_compid_ = 0;
  int vision_count_ = 0;
  ExtNavEstimator nav_;
  bool nav_was_healthy_ = false;
  std::optional<std::int64_t> nav_bad_since_ns_;
  struct GuidedTarget {
    core::Vec3 position;  ///< ENU, in the estimate's frame
    std::optional<double> yaw;
    core::Vec3 velocity = core::Vec3::Zero(), acceleration = core::Vec3::Zero();  ///< feed-forward
    std::int64_t received_ns = 0;
  };
  std::optional<GuidedTarget> guided_target_;
  core::Vec3 applied_offset_ = core::Vec3::Zero();  ///< truth - estimate last commanded
  double applied_yaw_offset_ = 0.0;
  int acks_dropped_ = 0;
};

}  // namespace morphnav::sim::fc
