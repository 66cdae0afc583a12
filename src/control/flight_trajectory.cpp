#include "control/flight_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace morphnav::control {

bool DoubleS::feasible(double length, double v0, double v1, double max_accel, double max_jerk) {
  // Eq. 3.17: the shortest distance over which the speed can change by |v1 - v0|.
  const double dv = std::abs(v1 - v0);
  const double tj = std::min(std::sqrt(dv / max_jerk), max_accel / max_jerk);
  const double need =
      tj < max_accel / max_jerk ? tj * (v0 + v1) : 0.5 * (v0 + v1) * (tj + dv / max_accel);
  return length >= need;
}

double DoubleS::reachableSpeed(double length, double v0, double max_speed, double max_accel,
                               double max_jerk) {
  // 1 % of the length kept back so that plan() meets the condition with room to spare.
  const double h = 0.99 * length;
  if (v0 >= max_speed || feasible(h, v0, max_speed, max_accel, max_jerk)) return max_speed;
  double lo = v0, hi = max_speed;  // lo reachable, hi not; feasibility is monotone in v1
  for (int i = 0; i < 60 && hi - lo > 1e-9; ++i) {
    const double mid = 0.5 * (lo + hi);
    (feasible(h, v0, mid, max_accel, max_jerk) ? lo : hi) = mid;
  }
  return lo;
}

DoubleS DoubleS::plan(double h, double v0, double v1, double vmax, double amax, double jmax) {
  if (!(h >= 0.0) || !std::isfinite(h) || !(vmax > 0.0) || !(amax > 0.0) || !(jmax > 0.0) ||
      !std::isfinite(vmax) || !std::isfinite(amax) || !std::isfinite(jmax))
    throw std::invalid_argument("DoubleS: length must be >= 0 and the limits > 0");
  if (!(v0 >= 0.0) || !(v1 >= 0.0) || v0 > vmax * (1 + 1e-9) || v1 > vmax * (1 + 1e-9))
    throw std::invalid_argument("DoubleS: boundary speeds must lie in [0, max speed]");
  v0 = std::min(v0, vmax), v1 = std::min(v1, vmax);
  if (!feasible(h, v0, v1, amax, jmax)) {
    // Not reachable: end at the nearest speed that is (bisection between v0 and v1).
    double ok = v0, bad = v1;
    for (int i = 0; i < 60 && std::abs(bad - ok) > 1e-12; ++i) {
      const double mid = 0.5 * (ok + bad);
      (feasible(h, v0, mid, amax, jmax) ? ok : bad) = mid;
    }
    v1 = ok;
  }
  DoubleS d;
  d.length = h, d.jerk = jmax, d.v0 = v0, d.v1 = v1;
  if (h <= 0.0) {
    d.peak_speed = v0;
    return d;
  }
  // Sec. 3.4.1, case 1: the speed limit is reached.
  const auto ramp = [&](double dv, double& tj, double& t) {
    if (dv * jmax < amax * amax) {
      tj = std::sqrt(dv / jmax);
      t = 2.0 * tj;
    } else {
      tj = amax / jmax;
      t = tj + dv / amax;
    }
  };
  ramp(vmax - v0, d.tj1, d.ta);
  ramp(vmax - v1, d.tj2, d.td);
  d.tv = h / vmax - 0.5 * d.ta * (1.0 + v0 / vmax) - 0.5 * d.td * (1.0 + v1 / vmax);
  if (d.tv < 0.0) {
    // Case 2: it is not; the acceleration limit is lowered until both phases have room for it.
    d.tv = 0.0;
    double a = amax;
    for (int it = 0; it < 2000; ++it, a *= 0.99) {
      const double tj = a / jmax;
      const double delta = std::pow(a, 4) / (jmax * jmax) + 2.0 * (v0 * v0 + v1 * v1) +
                           a * (4.0 * h - 2.0 * tj * (v0 + v1));
      d.tj1 = d.tj2 = tj;
      d.ta = (a * a / jmax - 2.0 * v0 + std::sqrt(delta)) / (2.0 * a);
      d.td = (a * a / jmax - 2.0 * v1 + std::sqrt(delta)) / (2.0 * a);
      if (d.ta < 0.0) {  // a deceleration only
        d.ta = d.tj1 = 0.0;
        d.td = 2.0 * h / (v1 + v0);
        d.tj2 = (jmax * h - std::sqrt(jmax * (jmax * h * h + (v1 + v0) * (v1 + v0) * (v1 - v0)))) /
                (jmax * (v1 + v0));
        break;
      }
      if (d.td < 0.0) {  // an acceleration only
        d.td = d.tj2 = 0.0;
        d.ta = 2.0 * h / (v1 + v0);
        d.tj1 = (jmax * h - std::sqrt(jmax * (jmax * h * h - (v1 + v0) * (v1 + v0) * (v1 - v0)))) /
                (jmax * (v1 + v0));
        break;
      }
      if (d.ta >= 2.0 * tj && d.td >= 2.0 * tj) break;
    }
  }
  d.accel_peak = jmax * d.tj1;
  d.decel_peak = jmax * d.tj2;
  d.peak_speed = d.ta > 0.0 ? v0 + (d.ta - d.tj1) * d.accel_peak : v0;
  return d;
}

void DoubleS::phase(double t, double from, double tj, double t_total, double peak_a, double& s,
                    double& v, double& a) const {
  const double j = jerk, vp = peak_speed;
  if (t < tj) {
    a = j * t;
    v = from + 0.5 * j * t * t;
    s = from * t + j * t * t * t / 6.0;
  } else if (t < t_total - tj) {
    a = peak_a;
    v = from + peak_a * (t - 0.5 * tj);
    s = from * t + peak_a / 6.0 * (3.0 * t * t - 3.0 * tj * t + tj * tj);
  } else {
    const double r = t_total - t;
    a = j * r;
    v = vp - 0.5 * j * r * r;
    s = 0.5 * (vp + from) * t_total - vp * r + j * r * r * r / 6.0;
  }
}

void DoubleS::evaluate(double t, double& s, double& v, double& a) const {
  const double total = duration();
  t = std::clamp(t, 0.0, total);
  if (t <= ta) {
    phase(t, v0, tj1, ta, accel_peak, s, v, a);
  } else if (t <= ta + tv) {
    s = 0.5 * (peak_speed + v0) * ta + peak_speed * (t - ta);
    v = peak_speed;
    a = 0.0;
  } else {
    phase(total - t, v1, tj2, td, decel_peak, s, v, a);  // the mirror image of a ramp from v1
    s = length - s;
    a = -a;
  }
}

FlightTrajectory::FlightTrajectory(const std::vector<core::Vec3>& waypoints,
                                   const TrajectoryLimits& lim, double corner_deviation_m) {
  if (waypoints.empty()) throw std::invalid_argument("FlightTrajectory: no waypoints");
  for (const auto& w : waypoints)
    if (!w.allFinite()) throw std::invalid_argument("FlightTrajectory: non-finite waypoint");
  if (!(lim.speed_xy > 0) || !(lim.climb_rate > 0) || !(lim.descent_rate > 0) ||
      !(lim.accel_xy > 0) || !(lim.accel_z > 0) || !(lim.jerk > 0) || !(corner_deviation_m >= 0) ||
      !std::isfinite(corner_deviation_m))
    throw std::invalid_argument("FlightTrajectory: limits must be > 0");
  // Drop repeated points: a zero-length segment has no direction.
  for (const auto& w : waypoints)
    if (waypoints_.empty() || (w - waypoints_.back()).norm() > 1e-6) waypoints_.push_back(w);
  const std::size_t n = waypoints_.size() - 1;  // segments
  junction_speed_.assign(n + 1, 0.0);
  radius_.assign(n + 1, 0.0);
  if (n == 0) return;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<core::Vec3> dir(n);
  std::vector<double> len(n), vmax(n), amax(n);
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec3 d = waypoints_[i + 1] - waypoints_[i];
    len[i] = d.norm();
    dir[i] = d / len[i];
    const double h = dir[i].head<2>().norm(), z = std::abs(dir[i].z());
    const double vz = dir[i].z() >= 0.0 ? lim.climb_rate : lim.descent_rate;
    vmax[i] = std::min(h > 1e-9 ? lim.speed_xy / h : inf, z > 1e-9 ? vz / z : inf);
    amax[i] = std::min(h > 1e-9 ? lim.accel_xy / h : inf, z > 1e-9 ? lim.accel_z / z : inf);
    nominal_duration_ += len[i] / vmax[i];
  }
  // Corner arcs: turning angle phi, tangent length t = R tan(phi / 2), deviation at the middle
  // R (1 / cos(phi / 2) - 1) <= corner_deviation_m, t <= half of either segment.
  std::vector<double> trim(n + 1, 0.0), phi(n + 1, 0.0);
  const double a_turn = std::min(lim.accel_xy, lim.accel_z);
  for (std::size_t k = 1; k < n; ++k) {
    phi[k] = std::acos(std::clamp(dir[k - 1].dot(dir[k]), -1.0, 1.0));
    junction_speed_[k] = std::min(vmax[k - 1], vmax[k]);
    if (phi[k] < 1e-6) continue;  // straight on
    if (phi[k] > 3.1) {           // turning back: no arc, a stop at the corner
      junction_speed_[k] = 0.0;
      continue;
    }
    const double half = 0.5 * phi[k];
    const double per_metre = 1.0 / std::cos(half) - 1.0;  // deviation / R
    double r = per_metre > 0.0 ? corner_deviation_m / per_metre : inf;
    const double t_max = 0.5 * std::min(len[k - 1], len[k]);
    if (!(r * std::tan(half) <= t_max)) r = t_max / std::tan(half);
    radius_[k] = r;
    trim[k] = r * std::tan(half);
    max_deviation_ = std::max(max_deviation_, r * per_metre);
    junction_speed_[k] = std::min(junction_speed_[k], std::sqrt(a_turn * r));
    // The arc's direction turns from one segment's to the other's; in between it may be steeper
    // than either (a climb turning back): the speed limits hold along all of it.
    for (int j = 1; j < 16; ++j) {
      const double l = j / 16.0;
      const core::Vec3 u =
          ((std::sin((1 - l) * phi[k]) * dir[k - 1] + std::sin(l * phi[k]) * dir[k]) /
           std::sin(phi[k]))
              .normalized();
      const double h = u.head<2>().norm(), z = std::abs(u.z());
      const double vz = u.z() >= 0.0 ? lim.climb_rate : lim.descent_rate;
      junction_speed_[k] = std::min(
          {junction_speed_[k], h > 1e-9 ? lim.speed_xy / h : inf, z > 1e-9 ? vz / z : inf});
    }
  }
  // Forward and backward passes over the straight pieces between the arcs.
  std::vector<double> piece_len(n);
  for (std::size_t i = 0; i < n; ++i)
    piece_len[i] = std::max(0.0, len[i] - trim[i] - trim[i + 1]);
  for (std::size_t i = 0; i < n; ++i)
    junction_speed_[i + 1] = std::min(
        junction_speed_[i + 1],
        DoubleS::reachableSpeed(piece_len[i], junction_speed_[i], vmax[i], amax[i], lim.jerk));
  for (std::size_t i = n; i-- > 0;)
    junction_speed_[i] = std::min(
        junction_speed_[i],
        DoubleS::reachableSpeed(piece_len[i], junction_speed_[i + 1], vmax[i], amax[i], lim.jerk));
  // The pieces: line 0, arc 1, line 1, ..., line n-1.
  double t = 0.0, s = 0.0;
  const auto add = [&](Piece p) {
    p.t0 = t, p.s0 = s;
    t += p.duration(), s += p.length;
    pieces_.push_back(p);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && radius_[i] > 0.0) {
      Piece arc;
      arc.arc = true;
      const core::Vec3& corner = waypoints_[i];
      const core::Vec3 start = corner - trim[i] * dir[i - 1];
      const core::Vec3 inward = (dir[i] - dir[i - 1]).normalized();  // the bisector, inside
      arc.radius = radius_[i];
      arc.centre = corner + inward * (radius_[i] / std::cos(0.5 * phi[i]));
      arc.e1 = (start - arc.centre) / radius_[i];
      arc.e2 = dir[i - 1];
      arc.length = radius_[i] * phi[i];
      arc.speed = junction_speed_[i];
      add(arc);
    }
    Piece line;
    line.from = waypoints_[i] + trim[i] * dir[i];
    line.dir = dir[i];
    line.length = piece_len[i];
    line.law = DoubleS::plan(piece_len[i], junction_speed_[i], junction_speed_[i + 1], vmax[i],
                             amax[i], lim.jerk);
    add(line);
  }
  duration_ = t;
  length_ = s;
}

const FlightTrajectory::Piece& FlightTrajectory::pieceAt(double t) const {
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t,
                                   [](double x, const Piece& p) { return x < p.t0; });
  return it == pieces_.begin() ? pieces_.front() : *(it - 1);
}

TrajectoryState FlightTrajectory::at(double t) const {
  TrajectoryState out;
  if (waypoints_.empty()) return out;
  if (pieces_.empty()) {  // a single waypoint
    out.position = waypoints_.front();
    return out;
  }
  t = std::clamp(t, 0.0, duration_);
  const Piece& p = pieceAt(t);
  const double into = std::clamp(t - p.t0, 0.0, p.duration());
  if (p.arc) {
    const double th = p.speed * into / p.radius;
    const core::Vec3 radial = std::cos(th) * p.e1 + std::sin(th) * p.e2;
    out.position = p.centre + p.radius * radial;
    out.velocity = p.speed * (-std::sin(th) * p.e1 + std::cos(th) * p.e2);
    out.acceleration = -(p.speed * p.speed / p.radius) * radial;
    return out;
  }
  double s = 0.0, v = 0.0, a = 0.0;
  p.law.evaluate(into, s, v, a);
  out.position = p.from + s * p.dir;
  out.velocity = v * p.dir;
  out.acceleration = a * p.dir;
  return out;
}

double FlightTrajectory::arcLengthAt(double t) const {
  if (pieces_.empty()) return 0.0;
  t = std::clamp(t, 0.0, duration_);
  const Piece& p = pieceAt(t);
  const double into = std::clamp(t - p.t0, 0.0, p.duration());
  if (p.arc) return p.s0 + p.speed * into;
  double s = 0.0, v = 0.0, a = 0.0;
  p.law.evaluate(into, s, v, a);
  return p.s0 + s;
}

double FlightTrajectory::timeAtArcLength(double s) const {
  // Arc length is non-decreasing in time: bisection to 1 ms.
  double lo = 0.0, hi = duration();
  if (s <= 0.0) return 0.0;
  if (s >= length()) return hi;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (arcLengthAt(mid) < s ? lo : hi) = mid;
  }
  return hi;
}

TrajectoryState compensatedSetpoint(const FlightTrajectory& traj, double t,
                                    const AutopilotDelays& delays) {
  const TrajectoryState now = traj.at(t);
  TrajectoryState out;
  out.position = now.position - delays.pose_s * now.velocity;
  out.velocity = now.velocity - delays.velocity_s * now.acceleration;
  out.acceleration = traj.at(t + delays.attitude_s).acceleration;
  return out;
}

}  // namespace morphnav::control
