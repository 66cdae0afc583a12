#include "sim/fc/ext_nav_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "core/clock.hpp"

namespace morphnav::sim::fc {

void ExtNavEstimator::recordTruth(std::int64_t t_ns, const AirframeState& s) {
  if (!cfg_.any()) return;
  if (!truth_.empty() && t_ns <= truth_.back().t_ns) truth_.pop_back();  // same tick: replace
  truth_.push_back({t_ns, s.position, core::yawOf(s.orientation)});
  const std::int64_t keep = core::secondsToNs(cfg_.history_s) + core::secondsToNs(0.1);
  while (truth_.size() > 2 && truth_.back().t_ns - truth_[1].t_ns > keep)
    truth_.pop_front();
}

ExtNavEstimator::Sample ExtNavEstimator::truthAt(std::int64_t t_ns) const {
  if (t_ns <= truth_.front().t_ns) return truth_.front();
  if (t_ns >= truth_.back().t_ns) return truth_.back();
  const auto it = std::lower_bound(truth_.begin(), truth_.end(), t_ns,
                                   [](const Sample& s, std::int64_t t) { return s.t_ns < t; });
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double w = double(t_ns - a.t_ns) / double(b.t_ns - a.t_ns);
  return {t_ns, a.p + w * (b.p - a.p), a.yaw + w * core::angleDiff(b.yaw, a.yaw)};
}

bool ExtNavEstimator::onVision(const core::Vec3& position, double yaw, std::int64_t capture_ns,
                               std::int64_t now_ns) {
  if (!cfg_.any() || truth_.empty() || !position.allFinite() || !std::isfinite(yaw)) return false;
  // The sim shares one clock with the companion, so usec is taken as the capture time (ArduPilot
  // jitter-corrects the remote stamp and subtracts VISO_DELAY_MS instead).
  capture_ns = std::clamp(capture_ns, now_ns - core::secondsToNs(cfg_.history_s), now_ns);
  if (have_vision_ && capture_ns < last_capture_ns_) return false;  // out of order
  const Sample t = truthAt(capture_ns);
  const core::Vec3 e = position - t.p;
  if (cfg_.pos_xy) err_p_.head<2>() = e.head<2>();
  if (cfg_.pos_z) err_p_.z() = e.z();
  if (cfg_.yaw) err_yaw_ = core::angleDiff(yaw, t.yaw);
  have_vision_ = true;
  last_capture_ns_ = capture_ns;
  last_arrival_ns_ = now_ns;
  ++fused_;
  return true;
}

bool ExtNavEstimator::healthy(std::int64_t now_ns) const {
  if (!cfg_.any()) return true;
  return have_vision_ && now_ns - last_arrival_ns_ <= core::secondsToNs(cfg_.timeout_s);
}

NavEstimate ExtNavEstimator::estimate(std::int64_t now_ns, const AirframeState& truth) const {
  NavEstimate e;
  e.position = truth.position + err_p_;
  e.yaw = core::wrapAngle(core::yawOf(truth.orientation) + err_yaw_);
  e.healthy = healthy(now_ns);
  return e;
}

}  // namespace morphnav::sim::fc
