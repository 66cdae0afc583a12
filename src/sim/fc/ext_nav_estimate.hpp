#pragma once
// The simulated EKF's position / yaw source, after ArduPilot's EK3_SRC1_POSXY / POSZ / YAW.
//
// Model. With ExternalNav (6) the estimate is the latest vision pose, placed at its capture
// time and propagated to now with the motion the IMU measured since. The IMU is taken as
// perfect, so that motion is the airframe's true displacement over the pose's age:
//   est(now) = vision(t_c) + truth(now) - truth(t_c) = truth(now) + e,  e = vision(t_c) -
//   truth(t_c)
// i.e. the vision error at capture time carries over and the latency decides which error; the
// control loop's own lag stays AirSimParams::feedback_delay_s. Without a vision pose for
// `timeout_s` (arrival time) the estimate is bad: ArduPilot then has no position (no
// LOCAL_POSITION_NED, EKF_STATUS_REPORT without POS_HORIZ_ABS). The last e is kept (dead
// reckoning). Axes left on their default source (GPS / baro / compass) are ground truth.

#include <cstdint>
#include <deque>

#include "core/geometry.hpp"
#include "sim/fc/airframe.hpp"

namespace morphnav::sim::fc {

struct ExtNavConfig {
  bool pos_xy = false;     ///< EK3_SRC1_POSXY = 6 (ExternalNav); off = 3 (GPS): ground truth
  bool pos_z = false;      ///< EK3_SRC1_POSZ = 6; off = 1 (Baro): ground truth
  bool yaw = false;        ///< EK3_SRC1_YAW = 6; off = 1 (Compass): ground truth
  double timeout_s = 0.5;  ///< no vision pose for this long (since arrival) = estimate bad
  double history_s = 1.0;  ///< capture stamps older than this (or in the future) are clamped
  bool any() const { return pos_xy || pos_z || yaw; }
  /// EK3_SRC1_POSXY = EK3_SRC1_POSZ = EK3_SRC1_YAW = 6.
  static ExtNavConfig externalNav() {
    ExtNavConfig c;
    c.pos_xy = c.pos_z = c.yaw = true;
    return c;
  }
};

struct NavEstimate {
  core::Vec3 position = core::Vec3::Zero();  ///< ENU
  double yaw = 0.0;                          ///< ENU
  bool healthy = true;                       ///< a position is known
};

class ExtNavEstimator {
 public:
  explicit ExtNavEstimator(ExtNavConfig config) : cfg_(config) {}

  /// The airframe's true state at clock time `t_ns` (what a perfect IMU integrates).
  void recordTruth(std::int64_t t_ns, const AirframeState& s);
  /// A vision pose (ENU position, ENU yaw) captured at `capture_ns`, arriving at `now_ns`.
  /// Returns false when ignored (disabled, non-finite, older than the last one).
  bool onVision(const core::Vec3& position, double yaw, std::int64_t capture_ns,
                std::int64_t now_ns);
  NavEstimate estimate(std::int64_t now_ns, const AirframeState& truth) const;
  bool healthy(std::int64_t now_ns) const;
  /// est - truth for the fused axes (zero for the others).
  const core::Vec3& positionError() const { return err_p_; }
  double yawError() const { return err_yaw_; }
  int posesFused() const { return fused_; }
  const ExtNavConfig& config() const { return cfg_; }

 private:
  struct Sample {
    std::int64_t t_ns;
    core::Vec3 p;
    double yaw;
  };
  Sample truthAt(std::int64_t t_ns) const;

  ExtNavConfig cfg_;
  std::deque<Sample> truth_;
  core::Vec3 err_p_ = core::Vec3::Zero();
  double err_yaw_ = 0.0;
  bool have_vision_ = false;
  std::int64_t last_capture_ns_ = 0;
  std::int64_t last_arrival_ns_ = 0;
  int fused_ = 0;
};

}  // namespace morphnav::sim::fc
