#pragma once
// The planner's energy for what the executive executed. Ground and transitions are the energy
// model's edge costs (C_g, C_t). A flight is priced with the model's hover power over the time
// the executive's own timing rules give it, because the model's P_f d / v_f assumes the robot is
// always cruising at v_f, while a real take-off climbs at the profile's climb rate, every
// autopilot command takes fc_latency_s to act, and LAND descends at the autopilot's LAND_SPEED.
// Everything here comes from the profile and ExecutiveParams, never from a measurement.

#include <vector>

#include "control/flight_trajectory.hpp"
#include "core/geometry.hpp"
#include "mission/mission_types.hpp"
#include "robot/energy_model.hpp"

namespace morphnav::mission {

/// The trajectory follower's limits: the profile's cruise speed, climb and descent rates, the
/// executive's trajectory acceleration and jerk.
control::TrajectoryLimits flightTrajectoryLimits(const robot::AirLimits& air,
                                                 const ExecutiveParams& params);

class EnergyPredictor {
 public:
  EnergyPredictor(const robot::EnergyModel& energy, const ExecutiveParams& params)
      : energy_(energy), params_(params) {}

  double groundJ(double length_m) const { return energy_.groundCostPerMetre() * length_m; }
  double morphJ(robot::LocomotionMode from, robot::LocomotionMode to) const {
    return energy_.transitionCost(from, to);
  }
  /// Carrot speed along a segment: v_f, slowed so the vertical part keeps the climb / descent
  /// rate and the horizontal part the profile's maximum speed.
  double segmentTime(const core::Vec3& a, const core::Vec3& b) const;
  /// Seconds from the first set-point along `route` until the vehicle holds its end: the
  /// trajectory's duration plus one latency and the settling allowance (trajectory follower),
  /// or the carrot's walk plus two latencies.
  /// `precise_arrival`: the hand-over waits for precise_arrival_xy_m (a landing spot with little
  /// room), which the settling allowance is for.
  double routeTime(const std::vector<core::Vec3>& route, bool precise_arrival) const;
  /// Seconds airborne for: take-off by `altitude`, the set-points along `route` (from the
  /// take-off point to the LAND hand-over point), then LAND from the hand-over height.
  double flightTime(double altitude, const std::vector<core::Vec3>& route,
                    bool precise_arrival) const;
  /// Energy of that flight: P_f x time + m g (net climb), clamped at >= 0 like C_f.
  double flightJ(double altitude, const std::vector<core::Vec3>& route, bool precise_arrival) const;

 private:
  const robot::EnergyModel& energy_;
  const ExecutiveParams& params_;
};

}  // namespace morphnav::mission
