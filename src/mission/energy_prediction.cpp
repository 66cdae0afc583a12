#include "mission/energy_prediction.hpp"

#include <algorithm>
#include <cmath>

namespace morphnav::mission {

double EnergyPredictor::segmentTime(const core::Vec3& a, const core::Vec3& b) const {
  const auto& air = energy_.profile().air;
  const core::Vec3 d = b - a;
  const double len = d.norm();
  const double horiz = d.head<2>().norm();
  const double rate = d.z() >= 0.0 ? air.climb_rate : air.descent_rate;
  double t = len / air.cruise_speed;
  t = std::max(t, horiz / air.max_speed);
  t = std::max(t, std::abs(d.z()) / rate);
  return t;
}

control::TrajectoryLimits flightTrajectoryLimits(const robot::AirLimits& air,
                                                 const ExecutiveParams& params) {
  control::TrajectoryLimits l;
  l.speed_xy = std::min(air.cruise_speed, air.max_speed);
  l.climb_rate = air.climb_rate;
  l.descent_rate = air.descent_rate;
  l.accel_xy = l.accel_z = params.trajectory_accel_mps2;
  l.jerk = params.trajectory_jerk_mps3;
  return l;
}

double EnergyPredictor::routeTime(const std::vector<core::Vec3>& route,
                                  bool precise_arrival) const {
  if (params_.flight_follower == FlightFollower::kTrajectory) {
    if (route.empty()) return params_.fc_latency_s;
    const control::FlightTrajectory traj(route,
                                         flightTrajectoryLimits(energy_.profile().air, params_),
                                         params_.trajectory_corner_deviation_m);
    return traj.duration() + params_.fc_latency_s +
           (precise_arrival ? params_.precise_arrival_settle_s : 0.0);
  }
  // The first carrot waits for the vehicle to react; the carrot then moves at its speed, and
  // the vehicle arrives one latency after the carrot stops.
  double t = 2.0 * params_.fc_latency_s;
  for (std::size_t i = 1; i < route.size(); ++i)
    t += segmentTime(route[i - 1], route[i]);
  return t;
}

double EnergyPredictor::flightTime(double altitude, const std::vector<core::Vec3>& route,
                                   bool precise_arrival) const {
  const auto& air = energy_.profile().air;
  // Take-off: the command's latency, then the climb at the climb rate.
  double t = params_.fc_latency_s + altitude / air.climb_rate;
  t += routeTime(route, precise_arrival);
  // LAND: latency, then the hand-over height at LAND_SPEED.
  t += params_.fc_latency_s + params_.land_handover_height_m / params_.land_speed_mps;
  return t;
}

double EnergyPredictor::flightJ(double altitude, const std::vector<core::Vec3>& route,
                                bool precise_arrival) const {
  const auto& p = energy_.profile();
  double climb = altitude;
  for (std::size_t i = 1; i < route.size(); ++i)
    climb += route[i].z() - route[i - 1].z();
  climb -= params_.land_handover_height_m;  // net height change of the whole flight
  const double e = energy_.hoverPowerW() * flightTime(altitude, route, precise_arrival) +
                   p.mass * p.gravity * climb;
  return std::max(0.0, e);
}

}  // namespace morphnav::mission
