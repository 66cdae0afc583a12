#include "stack/flight_tracking.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace morphnav::stack {

double FlightTracking::maxLandingError() const {
  return landing_errors_m.empty()
             ? 0.0
             : *std::max_element(landing_errors_m.begin(), landing_errors_m.end());
}

double horizontalClearance(const world::World& world, const core::Vec3& center,
                           const core::Vec3& half_extents, double yaw, double cap) {
  const auto grown = [&](double d) -> core::Vec3 { return half_extents + core::Vec3(d, d, 0.0); };
  if (world.boxCollides(center, half_extents, yaw)) return 0.0;
  if (!world.boxCollides(center, grown(cap), yaw)) return cap;
  double lo = 0.0, hi = cap;  // lo: free, hi: collides
  while (hi - lo > 0.01) {
    const double mid = 0.5 * (lo + hi);
    (world.boxCollides(center, grown(mid), yaw) ? hi : lo) = mid;
  }
  return lo;
}

void FlightTrackingMeter::sample(double t, const world::World& world, const sim::Vehicle& vehicle,
                                 const mission::Executive& exec) {
  const bool airborne = !vehicle.airState().landed;
  const core::Vec3 p = vehicle.pose().position;
  const auto& legs = exec.legs();
  const mission::Leg* leg = exec.legIndex() < legs.size() ? &legs[exec.legIndex()] : nullptr;
  if (!airborne) {
    if (was_airborne_ && leg && leg->kind == mission::Leg::Kind::kFly)
      out_.landing_errors_m.push_back((p - leg->target).head<2>().norm());
    was_airborne_ = false;
    flying_since_.reset();
    return;
  }
  was_airborne_ = true;
  ++out_.samples;
  const double gap =
      horizontalClearance(world, vehicle.collisionCenter(), vehicle.collisionHalfExtents(),
                          vehicle.pose().yaw(), FlightTracking::kClearanceCap);
  out_.min_horizontal_clearance_m =
      std::min(out_.min_horizontal_clearance_m.value_or(FlightTracking::kClearanceCap), gap);
  const auto& path = exec.flightPath();
  const mission::State s = exec.state();
  if (s != mission::State::kFlying && s != mission::State::kLanding) {
    if (s != mission::State::kTakingOff) flying_since_.reset();
    return;
  }
  if (path.empty()) return;
  if (!flying_since_) flying_since_ = t;
  if (t < *flying_since_ + exec.params().fc_latency_s) {
    out_.takeoff_overshoot_m = std::max(out_.takeoff_overshoot_m, p.z() - path.front().z());
    return;
  }
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i)
    d = std::min(d, core::distanceToSegment(p, path[i - 1], path[i]));
  if (s == mission::State::kLanding && leg)
    d = std::min(d, core::distanceToSegment(p, path.back(), leg->target));
  if (!std::isfinite(d)) return;
  ++out_.path_samples;
  sum_sq_ += d * d;
  out_.rms_path_deviation_m = std::sqrt(sum_sq_ / out_.path_samples);
  out_.max_path_deviation_m = std::max(out_.max_path_deviation_m, d);
}

}  // namespace morphnav::stack
