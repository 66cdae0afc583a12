// SimArduCopter's navigation side: vision input, the ExternalNav estimate's health (status
// texts, EKF failsafe) and the guided target shifted by the estimate's error.
#include <cmath>
#include <limits>

#include "core/frames.hpp"
#include "sim/fc/sim_arducopter.hpp"

namespace morphnav::sim::fc {

namespace mav = drivers::mavlink;
using mav::MavLandedState;

NavEstimate SimArduCopter::estimate() const {
  return nav_.estimate(clock_.nowNs(), airframe_.state());
}

void SimArduCopter::onVision(const mav::Message& m) {
  ++vision_count_;
  core::Vec3 ned;
  double yaw_enu = 0.0;
  std::uint64_t usec = 0;
  if (m.msgid == mav::VisionPositionEstimate::kId) {
    const auto v = *m.as<mav::VisionPositionEstimate>();
    ned = core::Vec3(v.x, v.y, v.z);
    yaw_enu = core::yawNedToEnu(v.yaw);
    usec = v.usec;
  } else {
    const auto o = *m.as<mav::Odometry>();
    if (o.frame_id != mav::mav_frame::kLocalFrd && o.frame_id != mav::mav_frame::kLocalNed) return;
    ned = core::Vec3(o.x, o.y, o.z);
    const core::Quat q(o.q[0], o.q[1], o.q[2], o.q[3]);
    if (!(q.norm() > 0.5)) return;
    yaw_enu = core::yawOf(core::orientationNedFrdToEnuFlu(q.normalized()));
    usec = o.time_usec;
  }
  const std::int64_t now = clock_.nowNs();
  constexpr std::uint64_t kMaxUsec = std::numeric_limits<std::int64_t>::max() / 1000;
  const std::int64_t capture = usec > 0 ? std::int64_t(std::min(usec, kMaxUsec)) * 1000 : now;
  nav_.onVision(core::nedToEnu(ned), yaw_enu, capture, now);
}

void SimArduCopter::updateEkfHealth() {
  if (!nav_.config().any()) return;
  const std::int64_t now = clock_.nowNs();
  const bool ok = nav_.healthy(now);
  if (ok != nav_was_healthy_) {  // our wording, not ArduPilot's exact texts
    statusText(ok ? mav::mav_severity::kInfo : mav::mav_severity::kCritical,
               ok ? "EKF3 IMU0 is using external nav data" : "EKF3 IMU0 external nav timeout");
    nav_was_healthy_ = ok;
  }
  if (ok) {
    nav_bad_since_ns_.reset();
    return;
  }
  if (!nav_bad_since_ns_) nav_bad_since_ns_ = now;
  const bool airborne = landed_ == MavLandedState::kInAir || landed_ == MavLandedState::kTakeoff;
  if (cfg_.ekf_failsafe_land && airborne && mode_ != mav::copter_mode::kLand &&
      now - *nav_bad_since_ns_ >= core::secondsToNs(cfg_.ekf_failsafe_s)) {
    statusText(mav::mav_severity::kCritical, "EKF Failsafe: changed to LAND mode");
    doSetMode(mav::copter_mode::kLand);
  }
}

void SimArduCopter::stopStaleMovingTarget() {
  if (!guided_target_) return;
  GuidedTarget& g = *guided_target_;
  if (g.velocity.isZero() && g.acceleration.isZero()) return;
  const double dt = 1e-9 * static_cast<double>(clock_.nowNs() - g.received_ns);
  if (dt <= cfg_.guided_timeout_s) return;
  // ModeGuided's timeout: hold where the target has moved on to.
  g.position += g.velocity * dt + 0.5 * g.acceleration * dt * dt;
  g.velocity.setZero();
  g.acceleration.setZero();
  commandTarget(true);
}

void SimArduCopter::commandTarget(bool force) {
  if (!guided_target_ || mode_ != mav::copter_mode::kGuided || landed_ != MavLandedState::kInAir)
    return;
  // The airframe flies on truth: aim it where truth must be for the estimate to hit the target.
  const core::Vec3 off = -nav_.positionError();
  const double yaw_off = -nav_.yawError();
  if (!force && (off - applied_offset_).norm() < 0.01 &&
      std::abs(core::angleDiff(yaw_off, applied_yaw_offset_)) < 0.01)
    return;
  std::optional<double> yaw;
  if (guided_target_->yaw) yaw = core::wrapAngle(*guided_target_->yaw + yaw_off);
  const GuidedTarget& g = *guided_target_;
  if (g.velocity.isZero() && g.acceleration.isZero()) {
    airframe_.setPositionTarget(g.position + off, yaw);
  } else {
    // A re-send (the estimate's offset moved) carries the target as the autopilot has moved it
    // on since it arrived, so the airframe's copy, integrated from when it takes effect, agrees.
    const double dt = 1e-9 * static_cast<double>(clock_.nowNs() - g.received_ns);
    airframe_.setTrajectoryTarget(
        g.position + g.velocity * dt + 0.5 * g.acceleration * dt * dt + off,
        g.velocity + g.acceleration * dt, g.acceleration, yaw);
  }
  applied_offset_ = off;
  applied_yaw_offset_ = yaw_off;
}

}  // namespace morphnav::sim::fc
