#pragma once
// A jerk-limited, time-parameterised flight trajectory through a polyline of air waypoints, for
// guided setpoints with velocity and acceleration feed-forward (the executive's flight follower).
//
// Geometry: every corner of the polyline is rounded by a circular arc tangent to both segments
// that stays within `corner_deviation_m` of the corner (and takes at most half of either
// segment), so the trajectory never leaves the polyline by more than that: the plan's clearance
// was checked on the polyline, and the deviation is part of the flight's tracking budget. This
// is the junction-deviation idea of look-ahead CNC planners, with the arc made explicit.
//
// Timing: each straight piece is flown with the seven-phase double-S motion law between two
// junction speeds (Biagiotti & Melchiorri, "Trajectory Planning for Automatic Machines and
// Robots", Springer 2008, sec. 3.4): jerk +-j, acceleration and speed up to the segment's limits
// (the horizontal speed and acceleration scaled by the horizontal share of its direction, the
// climb or descent rate and vertical acceleration by the vertical share). Each arc is flown at
// constant speed, at most sqrt(a R) (centripetal acceleration within the limit) and either
// neighbour's speed limit. A forward and a backward pass then lower the arc speeds to what each
// straight piece can reach from its neighbour under the jerk and acceleration limits (the
// feasibility condition, sec. 3.4 eq. 3.17). The trajectory starts and ends at rest.
//
// Cost: construction O(waypoints); at() O(log waypoints).

#include <vector>

#include "core/geometry.hpp"

namespace morphnav::control {

struct TrajectoryLimits {
  double speed_xy = 1.0;      ///< m/s
  double climb_rate = 0.75;   ///< m/s
  double descent_rate = 0.5;  ///< m/s
  double accel_xy = 1.0;      ///< m/s^2
  double accel_z = 1.0;       ///< m/s^2
  double jerk = 2.5;          ///< m/s^3 (along the path)
};

struct TrajectoryState {
  core::Vec3 position = core::Vec3::Zero();
  core::Vec3 velocity = core::Vec3::Zero();
  core::Vec3 acceleration = core::Vec3::Zero();
};

/// The double-S motion law over `length` from speed v0 to v1: acceleration (ta, jerk phases
/// tj1), cruise (tv) at peak_speed, deceleration (td, jerk phases tj2).
struct DoubleS {
  double length = 0.0, jerk = 0.0, v0 = 0.0, v1 = 0.0;
  double tj1 = 0.0, ta = 0.0, tv = 0.0, tj2 = 0.0, td = 0.0;
  double accel_peak = 0.0, decel_peak = 0.0, peak_speed = 0.0;

  /// Throws std::invalid_argument for a negative length, non-positive limits or boundary speeds
  /// outside [0, max_speed]; an infeasible pair (v1 not reachable from v0 within `length`,
  /// see feasible()) gives a law that ends at the reachable speed instead.
  static DoubleS plan(double length, double v0, double v1, double max_speed, double max_accel,
                      double max_jerk);
  static DoubleS restToRest(double length, double max_speed, double max_accel, double max_jerk) {
    return plan(length, 0.0, 0.0, max_speed, max_accel, max_jerk);
  }
  /// Whether the speed can change from v0 to v1 within `length` (sec. 3.4, eq. 3.17).
  static bool feasible(double length, double v0, double v1, double max_accel, double max_jerk);
  /// The highest speed reachable from v0 within `length` (the same condition), m/s.
  static double reachableSpeed(double length, double v0, double max_speed, double max_accel,
                               double max_jerk);
  double duration() const { return ta + tv + td; }
  /// Distance, speed and acceleration at t (clamped to [0, duration()]).
  void evaluate(double t, double& s, double& v, double& a) const;

 private:
  /// A phase from speed `from` to the peak speed with jerk phases `tj` over `t_total`.
  void phase(double t, double from, double tj, double t_total, double peak_a, double& s, double& v,
             double& a) const;
};

class FlightTrajectory {
 public:
  FlightTrajectory() = default;
  /// Throws std::invalid_argument for no waypoint, non-finite values or non-positive limits.
  FlightTrajectory(const std::vector<core::Vec3>& waypoints, const TrajectoryLimits& limits,
                   double corner_deviation_m = 0.03);

  bool empty() const { return waypoints_.empty(); }
  double duration() const { return duration_; }
  /// Length of the trajectory (the polyline with its corners rounded), m.
  double length() const { return length_; }
  /// The state at t seconds from the start (clamped to [0, duration()]).
  TrajectoryState at(double t) const;
  /// Arc length flown at t (clamped), m.
  double arcLengthAt(double t) const;
  /// The time (s from the start) at which the arc length `s` is reached (clamped).
  double timeAtArcLength(double s) const;
  const std::vector<core::Vec3>& waypoints() const { return waypoints_; }
  /// Speeds through the waypoints' corner arcs, m/s (0 at both ends).
  const std::vector<double>& junctionSpeeds() const { return junction_speed_; }
  /// Radius of each waypoint's corner arc, m (0 at the ends and where there is no corner).
  const std::vector<double>& cornerRadii() const { return radius_; }
  /// The largest distance of the trajectory from the polyline (at an arc's middle), m.
  double maxDeviation() const { return max_deviation_; }
  /// The time the segments take at their own speed limits, without any acceleration (the
  /// carrot's walk), s.
  double nominalDuration() const { return nominal_duration_; }

 private:
  struct Piece {
    bool arc = false;
    double t0 = 0.0, s0 = 0.0;  ///< start time and arc length
    double length = 0.0;
    // Line: from `from` along `dir`, timed by `law`.
    core::Vec3 from = core::Vec3::Zero(), dir = core::Vec3::Zero();
    DoubleS law;
    // Arc: centre, radius, unit vectors to the start point and along the start tangent,
    // constant speed.
    core::Vec3 centre = core::Vec3::Zero(), e1 = core::Vec3::Zero(), e2 = core::Vec3::Zero();
    double radius = 0.0, speed = 0.0;
    double duration() const { return arc ? (speed > 0.0 ? length / speed : 0.0) : law.duration(); }
  };
  const Piece& pieceAt(double t) const;

  std::vector<core::Vec3> waypoints_;
  std::vector<double> junction_speed_, radius_;  ///< per waypoint
  std::vector<Piece> pieces_;
  double duration_ = 0.0, length_ = 0.0, max_deviation_ = 0.0, nominal_duration_ = 0.0;
};

/// The loop delays of the autopilot a trajectory is streamed to (compensatedSetpoint).
struct AutopilotDelays {
  double pose_s = 0.3;       ///< age of the position estimate its position loop acts on
  double velocity_s = 0.1;   ///< age of the velocity estimate its velocity loop acts on
  double attitude_s = 0.15;  ///< time constant of the lean (acceleration) response to its demand
};

/// The set-point for trajectory time t that a cascaded position controller with these delays
/// tracks without running ahead: the position the estimate pose_s old will show (p - v pose_s),
/// the velocity the estimate velocity_s old will show (v - a velocity_s), and the acceleration
/// attitude_s ahead (the lean needs that long). Each loop then compares its set-point with an
/// estimate of the same age. Uncompensated, the vehicle leads by v x pose_s and overshoots each
/// stop: 0.28 m on a 4 m step in the simulator, 0.03 m compensated (tests/sim/test_air.cpp).
TrajectoryState compensatedSetpoint(const FlightTrajectory& traj, double t,
                                    const AutopilotDelays& delays);

}  // namespace morphnav::control
