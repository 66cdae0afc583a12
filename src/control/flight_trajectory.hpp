#pragma once
// A jerk-limited, time-parameterised flight trajectory through a polyline of air waypoints, for
// guided setpoints with velocity and acceleration feed-forward (the executive's flight follower).
//
// The polyline is cut at its corners (a direction change above `corner_angle_rad`) into straight
// runs. Each run is flown rest to rest along its arc length with the seven-phase double-S profile
// (Biagiotti & Melchiorri, "Trajectory Planning for Automatic Machines and Robots", Springer
// 2008, sec. 3.4, with v0 = v1 = 0): jerk +-j, acceleration up to a, speed up to v. So the
// trajectory follows the polyline exactly (no corner cutting, which a clearance-checked plan
// needs) and stops at each corner and at the end; kinks below the corner angle are flown through
// at speed (the velocity turns by at most 2 v sin(angle / 2)).
//
// A run's limits are the most restrictive of its segments': horizontal speed and acceleration
// scaled by the horizontal share of the direction, climb or descent rate and vertical
// acceleration by the vertical share.
//
// Cost: construction O(waypoints); at() O(log runs + segments of the run).

#include <vector>

#include "core/geometry.hpp"

namespace morphnav::control {

struct TrajectoryLimits {
  double speed_xy = 1.0;      ///< m/s
  double climb_rate = 0.75;   ///< m/s
  double descent_rate = 0.5;  ///< m/s
  double accel_xy = 1.0;      ///< m/s^2
  double accel_z = 1.0;       ///< m/s^2
  double jerk = 2.5;          ///< m/s^3 (along the run)
};

struct TrajectoryState {
  core::Vec3 position = core::Vec3::Zero();
  core::Vec3 velocity = core::Vec3::Zero();
  core::Vec3 acceleration = core::Vec3::Zero();
};

/// The double-S motion law, rest to rest over `length`: duration 2 Ta + Tv, jerk phases Tj.
struct DoubleS {
  double length = 0.0, jerk = 0.0;
  double tj = 0.0, ta = 0.0, tv = 0.0;  ///< jerk, acceleration (incl. jerk) and cruise phases, s
  double peak_accel = 0.0, peak_speed = 0.0;

  /// Throws std::invalid_argument for a negative length or non-positive limits.
  static DoubleS restToRest(double length, double max_speed, double max_accel, double max_jerk);
  double duration() const { return 2.0 * ta + tv; }
  /// Arc length, speed and acceleration at t (clamped to [0, duration()]).
  void evaluate(double t, double& s, double& v, double& a) const;

 private:
  void accelPhase(double t, double& s, double& v, double& a) const;
};

class FlightTrajectory {
 public:
  FlightTrajectory() = default;
  /// Throws std::invalid_argument for fewer than one waypoint or non-finite values.
  FlightTrajectory(const std::vector<core::Vec3>& waypoints, const TrajectoryLimits& limits,
                   double corner_angle_rad = 0.17);

  bool empty() const { return runs_.empty(); }
  double duration() const {
    return runs_.empty() ? 0.0 : runs_.back().t0 + runs_.back().law.duration();
  }
  double length() const { return length_; }
  /// The state at t seconds from the start (clamped to [0, duration()]).
  TrajectoryState at(double t) const;
  /// Arc length flown at t (clamped), m.
  double arcLengthAt(double t) const;
  /// The time (s from the start) at which the arc length `s` is reached (clamped).
  double timeAtArcLength(double s) const;
  const std::vector<core::Vec3>& waypoints() const { return waypoints_; }
  /// Indices into waypoints() where a run ends (the trajectory stops there).
  std::vector<std::size_t> stops() const;

 private:
  struct Run {
    std::size_t first = 0, last = 0;  ///< waypoint indices
    double s0 = 0.0;                  ///< arc length at its start
    double t0 = 0.0;                  ///< start time
    DoubleS law;
  };
  const Run& runAt(double t) const;
  /// Position and unit tangent at arc length s within run r.
  void pointAt(const Run& r, double s, core::Vec3& p, core::Vec3& tangent) const;

  std::vector<core::Vec3> waypoints_;
  std::vector<double> cumulative_;  ///< arc length at each waypoint
  std::vector<Run> runs_;
  double length_ = 0.0;
};

}  // namespace morphnav::control
