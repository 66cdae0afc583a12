#include "control/flight_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace morphnav::control {

DoubleS DoubleS::restToRest(double length, double max_speed, double max_accel, double max_jerk) {
  if (!(length >= 0.0) || !std::isfinite(length) || !(max_speed > 0.0) || !(max_accel > 0.0) ||
      !(max_jerk > 0.0))
    throw std::invalid_argument("DoubleS: length must be >= 0 and the limits > 0");
  DoubleS d;
  d.length = length;
  d.jerk = max_jerk;
  if (length == 0.0) return d;
  // Biagiotti & Melchiorri (3.30)-(3.33) with v0 = v1 = 0: first assume the speed limit is reached.
  if (max_speed * max_jerk >= max_accel * max_accel) {
    d.tj = max_accel / max_jerk;
    d.ta = d.tj + max_speed / max_accel;
  } else {
    d.tj = std::sqrt(max_speed / max_jerk);
    d.ta = 2.0 * d.tj;
  }
  d.tv = length / max_speed - d.ta;
  if (d.tv < 0.0) {
    // Too short to reach the speed limit: the acceleration limit, or not even that.
    d.tv = 0.0;
    d.tj = max_accel / max_jerk;
    d.ta = 0.5 * (d.tj + std::sqrt(d.tj * d.tj + 4.0 * length / max_accel));
    if (d.ta < 2.0 * d.tj) {
      d.tj = std::cbrt(length / (2.0 * max_jerk));
      d.ta = 2.0 * d.tj;
    }
  }
  d.peak_accel = max_jerk * d.tj;
  d.peak_speed = d.peak_accel * (d.ta - d.tj);
  return d;
}

void DoubleS::accelPhase(double t, double& s, double& v, double& a) const {
  const double j = jerk, tj = this->tj, ta = this->ta, al = peak_accel, vl = peak_speed;
  if (t < tj) {
    a = j * t;
    v = 0.5 * j * t * t;
    s = j * t * t * t / 6.0;
  } else if (t < ta - tj) {
    a = al;
    v = al * (t - 0.5 * tj);
    s = al / 6.0 * (3.0 * t * t - 3.0 * tj * t + tj * tj);
  } else {
    const double r = ta - t;
    a = j * r;
    v = vl - 0.5 * j * r * r;
    s = 0.5 * vl * ta - vl * r + j * r * r * r / 6.0;
  }
}

void DoubleS::evaluate(double t, double& s, double& v, double& a) const {
  const double total = duration();
  t = std::clamp(t, 0.0, total);
  if (length == 0.0) {
    s = v = a = 0.0;
  } else if (t <= ta) {
    accelPhase(t, s, v, a);
  } else if (t <= ta + tv) {
    s = 0.5 * peak_speed * ta + peak_speed * (t - ta);
    v = peak_speed;
    a = 0.0;
  } else {
    accelPhase(total - t, s, v, a);  // the deceleration mirrors the acceleration
    s = length - s;
    a = -a;
  }
}

FlightTrajectory::FlightTrajectory(const std::vector<core::Vec3>& waypoints,
                                   const TrajectoryLimits& lim, double corner_angle_rad) {
  if (waypoints.empty()) throw std::invalid_argument("FlightTrajectory: no waypoints");
  for (const auto& w : waypoints)
    if (!w.allFinite()) throw std::invalid_argument("FlightTrajectory: non-finite waypoint");
  // Drop repeated points: a zero-length segment has no direction.
  for (const auto& w : waypoints)
    if (waypoints_.empty() || (w - waypoints_.back()).norm() > 1e-6) waypoints_.push_back(w);
  cumulative_.assign(1, 0.0);
  for (std::size_t i = 1; i < waypoints_.size(); ++i)
    cumulative_.push_back(cumulative_.back() + (waypoints_[i] - waypoints_[i - 1]).norm());
  length_ = cumulative_.back();
  const auto dir = [&](std::size_t i) -> core::Vec3 {  // of segment i -> i + 1
    return (waypoints_[i + 1] - waypoints_[i]).normalized();
  };
  const double cos_corner = std::cos(corner_angle_rad);
  const double inf = std::numeric_limits<double>::infinity();
  std::size_t first = 0;
  double t = 0.0;
  while (true) {
    // Extend the run while the direction changes by less than the corner angle.
    std::size_t last = std::min(first + 1, waypoints_.size() - 1);
    while (last + 1 < waypoints_.size() && dir(last - 1).dot(dir(last)) >= cos_corner)
      ++last;
    double vmax = inf, amax = inf;
    for (std::size_t i = first; i < last; ++i) {
      const core::Vec3 u = dir(i);
      const double h = u.head<2>().norm(), z = std::abs(u.z());
      const double vz = u.z() >= 0.0 ? lim.climb_rate : lim.descent_rate;
      vmax = std::min({vmax, h > 1e-9 ? lim.speed_xy / h : inf, z > 1e-9 ? vz / z : inf});
      amax = std::min({amax, h > 1e-9 ? lim.accel_xy / h : inf, z > 1e-9 ? lim.accel_z / z : inf});
    }
    Run r;
    r.first = first;
    r.last = last;
    r.s0 = cumulative_[first];
    r.t0 = t;
    const double len = cumulative_[last] - cumulative_[first];
    r.law = DoubleS::restToRest(len, std::isfinite(vmax) ? vmax : lim.speed_xy,
                                std::isfinite(amax) ? amax : lim.accel_xy, lim.jerk);
    t += r.law.duration();
    runs_.push_back(r);
    if (last + 1 >= waypoints_.size()) break;
    first = last;
  }
}

const FlightTrajectory::Run& FlightTrajectory::runAt(double t) const {
  auto it = std::upper_bound(runs_.begin(), runs_.end(), t,
                             [](double x, const Run& r) { return x < r.t0; });
  return it == runs_.begin() ? runs_.front() : *(it - 1);
}

void FlightTrajectory::pointAt(const Run& r, double s, core::Vec3& p, core::Vec3& tangent) const {
  const double at = r.s0 + s;
  std::size_t i = r.first;
  while (i + 1 < r.last && cumulative_[i + 1] < at)
    ++i;
  if (r.last == r.first) {  // a single waypoint
    p = waypoints_[r.first];
    tangent.setZero();
    return;
  }
  const double seg = cumulative_[i + 1] - cumulative_[i];
  const double u = seg > 0.0 ? std::clamp((at - cumulative_[i]) / seg, 0.0, 1.0) : 0.0;
  tangent = (waypoints_[i + 1] - waypoints_[i]) / seg;
  p = waypoints_[i] + u * (waypoints_[i + 1] - waypoints_[i]);
}

TrajectoryState FlightTrajectory::at(double t) const {
  TrajectoryState out;
  if (runs_.empty()) return out;
  const Run& r = runAt(t);
  double s = 0.0, v = 0.0, a = 0.0;
  r.law.evaluate(t - r.t0, s, v, a);
  core::Vec3 tangent;
  pointAt(r, s, out.position, tangent);
  out.velocity = v * tangent;
  out.acceleration = a * tangent;
  return out;
}

double FlightTrajectory::arcLengthAt(double t) const {
  if (runs_.empty()) return 0.0;
  const Run& r = runAt(t);
  double s = 0.0, v = 0.0, a = 0.0;
  r.law.evaluate(t - r.t0, s, v, a);
  return r.s0 + s;
}

double FlightTrajectory::timeAtArcLength(double s) const {
  // Arc length is non-decreasing in time: bisection to 1 ms.
  double lo = 0.0, hi = duration();
  if (s <= 0.0) return 0.0;
  if (s >= length_) return hi;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (arcLengthAt(mid) < s ? lo : hi) = mid;
  }
  return hi;
}

std::vector<std::size_t> FlightTrajectory::stops() const {
  std::vector<std::size_t> out;
  for (const auto& r : runs_)
    out.push_back(r.last);
  return out;
}

}  // namespace morphnav::control
