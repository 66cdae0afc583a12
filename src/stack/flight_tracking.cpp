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
    if (was_airborne_ && leg && leg->kind == mission::Leg::Kind::kFly) {
      out_.landing_errors_m.push_back((p - leg->target).head<2>().norm());
      if (!out_.flights.empty()) out_.flights.back().landing_error_m = out_.landing_errors_m.back();
    }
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
  if (!flying_since_) {
    flying_since_ = t;
    out_.flights.push_back({});
    out_.flights.back().start_s = t;
    flight_sum_sq_ = 0.0;
    holding_ = false;
  }
  FlightRecord& fr = out_.flights.back();
  if (t < *flying_since_ + exec.params().fc_latency_s) {
    out_.takeoff_overshoot_m = std::max(out_.takeoff_overshoot_m, p.z() - path.front().z());
    fr.takeoff_overshoot_m = std::max(fr.takeoff_overshoot_m, p.z() - path.front().z());
    return;
  }
  // The end of the path: overshoot along the final approach, and the hold before LAND.
  const core::Vec3& handover = path.back();
  if (s == mission::State::kFlying && (p - handover).norm() < 0.05) {
    const double yaw = vehicle.pose().yaw();
    if (!holding_) z_min_ = z_max_ = p.z(), yaw_min_ = yaw_max_ = yaw;
    holding_ = true;
  }
  if (holding_ && s == mission::State::kFlying) {
    const double yaw = vehicle.pose().yaw();
    z_min_ = std::min(z_min_, p.z()), z_max_ = std::max(z_max_, p.z());
    yaw_min_ = std::min(yaw_min_, yaw), yaw_max_ = std::max(yaw_max_, yaw);
    fr.hold_z_pp_m = z_max_ - z_min_;
    fr.hold_yaw_pp_rad = yaw_max_ - yaw_min_;
    if (path.size() >= 2) {
      const core::Vec3 approach = (handover - path[path.size() - 2]).normalized();
      fr.end_overshoot_m = std::max(fr.end_overshoot_m, (p - handover).dot(approach));
    }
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
  ++fr.path_samples;
  flight_sum_sq_ += d * d;
  fr.rms_path_deviation_m = std::sqrt(flight_sum_sq_ / fr.path_samples);
  fr.max_path_deviation_m = std::max(fr.max_path_deviation_m, d);
}

}  // namespace morphnav::stack
