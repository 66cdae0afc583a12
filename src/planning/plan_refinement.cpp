#include "planning/plan_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace morphnav::planning {
namespace {

constexpr double kSlideProbe = 0.05;  // m between landing-spot probes along a slide
constexpr int kSlideBisections = 5;   // then refine the last step to kSlideProbe / 32
constexpr double kMinSlide = 0.01;    // m: shorter moves are not worth a re-plan
constexpr int kMarginRounds = 4;      // rope: hull margins 0, res/4, res/2, 3 res/4
constexpr int kRefineRounds = 3;      // rounds of local search per flight (both ends interact)
// Drive waypoints next to a switch point that a moved point may be re-routed from.
constexpr std::size_t kRerouteWindow = 8;

// The take-off point above a landed flight end (a point on a drivable surface), else p itself.
core::Vec3 lifted(const MmPrmContext& ctx, const core::Vec3& p) {
  const RoadmapNode n = classifyPoint(ctx, p);
  if (n.kind == NodeKind::kGround) return n.position + core::Vec3(0, 0, takeoffHeight(ctx));
  return p;
}

// a, mid..., b without repeated points.
std::vector<core::Vec3> assemble(const core::Vec3& a, const std::vector<core::Vec3>& mid,
                                 const core::Vec3& b) {
  std::vector<core::Vec3> out{a};
  for (const auto& p : mid) {
    if ((p - out.back()).norm() > 1e-9) out.push_back(p);
  }
  if ((b - out.back()).norm() > 1e-9) out.push_back(b);
  return out;
}

double flightCeiling(const MmPrmContext& ctx) {
  return std::min(ctx.bounds.max.z() - ctx.air->radius(),
                  ctx.ground_height + ctx.energy->profile().air.max_altitude);
}

// Lowest altitude at (x, y) from which the column up to `top` is clear for the UAS sphere, not
// below `bottom`, to within a quarter voxel; NaN when `top` itself is not clear. Sphere tracing
// down the column: DistanceField::distance is quantised to voxels, so a step of distance - radius
// may land inside; then the step is halved down to the quarter voxel.
double lowestClear(const MmPrmContext& ctx, double x, double y, double top, double bottom) {
  const auto& field = ctx.air->field();
  const double r = ctx.air->radius();
  const double min_step = 0.25 * field.resolution();
  double z = top;
  double d = field.distance({x, y, z});
  if (d < r) return std::nan("");
  double step = std::max(d - r, min_step);
  while (z > bottom) {
    const double next = std::max(bottom, z - step);
    const double dn = field.distance({x, y, next});
    if (dn < r) {
      if (step <= min_step) break;
      step = std::max(0.5 * step, min_step);
      continue;
    }
    z = next;
    d = dn;
    step = std::max(d - r, min_step);
  }
  return z;
}

// Largest t <= max_t such that p + t u (u a horizontal unit vector) and every probe before it
// are landing spots on `surface`.
double slideLimit(const MmPrmContext& ctx, const core::Vec3& p, const core::Vec3& u, int surface,
                  double max_t) {
  auto ok = [&](double t) {
    const RoadmapNode n = classifyPoint(ctx, p + t * u);
    return n.kind == NodeKind::kGround && n.surface == surface && n.landing;
  };
  double good = 0.0;
  double bad = -1.0;
  while (good < max_t) {
    const double t = std::min(max_t, good + kSlideProbe);
    if (!ok(t)) {
      bad = t;
      break;
    }
    good = t;
  }
  if (bad < 0.0) return good;
  for (int k = 0; k < kSlideBisections; ++k) {
    const double mid = 0.5 * (good + bad);
    (ok(mid) ? good : bad) = mid;
  }
  return good;
}

// The old flight's waypoints strictly between its take-off points, re-attached to new ends; empty
// when a changed leg is not clear.
std::vector<core::Vec3> reattach(const MmPrmContext& ctx, const std::vector<core::Vec3>& old,
                                 const core::Vec3& a, const core::Vec3& b) {
  std::size_t first = 1, last = old.size() - 1;  // interior: [first, last)
  if (first < last && (old[first] - lifted(ctx, old.front())).norm() < 1e-9) ++first;
  if (first < last && (old[last - 1] - lifted(ctx, old.back())).norm() < 1e-9) --last;
  std::vector<core::Vec3> mid{lifted(ctx, a)};
  mid.insert(mid.end(), old.begin() + static_cast<long>(first),
             old.begin() + static_cast<long>(last));
  mid.push_back(lifted(ctx, b));
  if (!ctx.air->motionValid(mid[0], mid[1])) return {};
  if (mid.size() > 2 && !ctx.air->motionValid(mid[mid.size() - 2], mid.back())) return {};
  return assemble(a, mid, b);
}

// The cheaper of the rope and the re-attached old flight between new ends a and b.
std::vector<core::Vec3> bestFlight(const MmPrmContext& ctx, const std::vector<core::Vec3>& old,
                                   const core::Vec3& a, const core::Vec3& b, double* energy) {
  const auto& e = *ctx.energy;
  std::vector<core::Vec3> best = ropeFlight(ctx, a, b);
  double best_e =
      best.empty() ? std::numeric_limits<double>::infinity() : polylineEnergy(e, best, true);
  std::vector<core::Vec3> other = reattach(ctx, old, a, b);
  if (!other.empty()) {
    const double oe = polylineEnergy(e, other, true);
    if (oe < best_e) {
      best = std::move(other);
      best_e = oe;
    }
  }
  *energy = best_e;
  return best;
}

// A drive re-routed to end (take_off) or start (else) at q: the graph path's drive `route` up to
// its earliest waypoint with a valid straight leg to q (from its latest waypoint that has one;
// among the kRerouteWindow waypoints next to the switch point), else the current drive `d`
// through its old end point. Empty when neither is valid.
std::vector<core::Vec3> rerouteDrive(const MmPrmContext& ctx, const std::vector<core::Vec3>& route,
                                     const std::vector<core::Vec3>& d, bool take_off,
                                     const core::Vec3& q) {
  const std::size_t n = route.size();
  const std::size_t window = std::min(n, kRerouteWindow);
  std::vector<core::Vec3> out;
  for (std::size_t i = n - window; i < n; ++i) {
    const std::size_t j = take_off ? i : n - 1 - i;
    if (!ctx.ground->motionValid(route[j], q)) continue;
    if (take_off) {
      out.assign(route.begin(), route.begin() + static_cast<long>(j) + 1);
      out.push_back(q);
    } else {
      out.push_back(q);
      out.insert(out.end(), route.begin() + static_cast<long>(j), route.end());
    }
    return out;
  }
  const core::Vec3& p = take_off ? d.back() : d.front();
  if (!ctx.ground->motionValid(p, q)) return {};
  out = d;
  if (take_off) {
    out.push_back(q);
  } else {
    out.insert(out.begin(), q);
  }
  return out;
}

// A flight and, for each of its ends where the robot morphs on the ground next to a drive, that
// drive and morph (the take-off is end 0, the flight's first point; the landing end 1, its last).
struct FlightEnds {
  PlanSegment* flight = nullptr;
  PlanSegment* drive[2] = {nullptr, nullptr};
  PlanSegment* morph[2] = {nullptr, nullptr};
  int surface[2] = {-1, -1};
  std::vector<core::Vec3> route[2];  ///< the drives as the graph path had them
  int moves = 0;                     ///< moves kept

  bool movable(int k) const { return drive[k] != nullptr; }
  const core::Vec3& point(int k) const {
    return k == 0 ? flight->waypoints.front() : flight->waypoints.back();
  }
  /// Where the drive to (from) end k would come from if the end moved a little: its earliest
  /// (latest) waypoint in straight view of the end.
  core::Vec3 neighbour(const MmPrmContext& ctx, int k) const {
    const auto d = rerouteDrive(ctx, route[k], drive[k]->waypoints, k == 0, point(k));
    return d.size() < 2 ? point(k) : (k == 0 ? d[d.size() - 2] : d[1]);
  }
};

enum class Move { kInvalid, kNoGain, kApplied };

// Moves the ends of the flight to q[0] and q[1] (an end that cannot move must stay). Kept when
// every moved end is a landing spot of its surface, the drives to them stay valid, a flight
// between them is found and the energy of the changed segments drops.
Move tryMove(const MmPrmContext& ctx, FlightEnds& f, const core::Vec3 (&q)[2]) {
  const auto& e = *ctx.energy;
  std::vector<core::Vec3> drive[2];
  core::Vec3 to[2] = {f.point(0), f.point(1)};
  double old_energy = f.flight->energy_j, new_energy = 0.0;
  bool any = false;
  for (int k = 0; k < 2; ++k) {
    const core::Vec3 p = f.point(k);
    if ((q[k] - p).norm() < kMinSlide) continue;
    if (!f.movable(k)) return Move::kInvalid;
    const RoadmapNode n = classifyPoint(ctx, q[k]);
    if (n.kind != NodeKind::kGround || n.surface != f.surface[k] || !n.landing) {
      return Move::kInvalid;
    }
    drive[k] = rerouteDrive(ctx, f.route[k], f.drive[k]->waypoints, k == 0, n.position);
    if (drive[k].empty()) return Move::kInvalid;
    const auto& d = drive[k];
    to[k] = n.position;
    old_energy += f.drive[k]->energy_j;
    new_energy += polylineEnergy(e, d, false);
    any = true;
  }
  if (!any) return Move::kInvalid;
  // Every flight between the two climbs and descends through their take-off points, so the
  // straight one (unclamped: m g dz telescopes) bounds its energy from below.
  const core::Vec3 up[2] = {lifted(ctx, to[0]), lifted(ctx, to[1])};
  const double flight_bound = e.flyingEdgeCostUnclamped(to[0], up[0]) +
                              e.flyingEdgeCostUnclamped(up[0], up[1]) +
                              e.flyingEdgeCostUnclamped(up[1], to[1]);
  if (new_energy + flight_bound >= old_energy - 1e-6) return Move::kNoGain;
  double flight_energy = 0.0;
  std::vector<core::Vec3> flight =
      bestFlight(ctx, f.flight->waypoints, to[0], to[1], &flight_energy);
  if (flight.empty()) return Move::kInvalid;
  if (new_energy + flight_energy >= old_energy - 1e-6) return Move::kNoGain;
  for (int k = 0; k < 2; ++k) {
    if (drive[k].empty()) continue;
    f.drive[k]->waypoints = std::move(drive[k]);
    f.drive[k]->energy_j = polylineEnergy(e, f.drive[k]->waypoints, false);
    f.drive[k]->length_m = polylineLength(f.drive[k]->waypoints);
    f.morph[k]->waypoints = {to[k]};
  }
  f.flight->waypoints = std::move(flight);
  f.flight->energy_j = flight_energy;
  f.flight->length_m = polylineLength(f.flight->waypoints);
  ++f.moves;
  return Move::kApplied;
}

core::Vec3 horizontalUnit(const core::Vec3& v) {
  const core::Vec3 h(v.x(), v.y(), 0.0);
  const double n = h.norm();
  return n < 1e-9 ? core::Vec3::Zero() : core::Vec3(h / n);
}

// Horizontal unit vector away from the nearest obstacle of the costmap (its distance gradient),
// zero where the distance is flat.
core::Vec3 awayFromObstacles(const MmPrmContext& ctx, const core::Vec3& p) {
  const double h = 2.0 * ctx.ground->costmap().resolution();
  const auto& g = *ctx.ground;
  const core::Vec3 dx(h, 0, 0), dy(0, h, 0);
  return horizontalUnit(core::Vec3(g.obstacleDistance(p + dx) - g.obstacleDistance(p - dx),
                                   g.obstacleDistance(p + dy) - g.obstacleDistance(p - dy), 0.0));
}

// Minimises a convex function of t on [lo, hi] (golden section).
template <typename F>
double minimiseConvex(F f, double lo, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 40 && hi - lo > 1e-3; ++it) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
  }
  return 0.5 * (lo + hi);
}

// One round of local search on the ends of a flight; true when one moved. Candidates, each kept
// only when tryMove accepts it:
//  1. an end towards the other end, as far as the landing-spot rule allows (the take-off point
//     ends up where the UAS just clears the obstacle), or half as far;
//  2. an end along the obstacle boundary (perpendicular to the gradient of the costmap's obstacle
//     distance), to the point that minimises the drive energy plus the flight energy per metre
//     times the horizontal distance to the other end (the flight crosses the obstacle squarely);
//  3. both ends together along the take-off's boundary (the whole flight shifts along a wall to
//     where the two drives are shortest);
//  4. an end towards the flight's first waypoint seen from it that is horizontally away, when
//     that is another direction than 1 (a flight that turns).
bool refineFlightEnds(const MmPrmContext& ctx, FlightEnds& f) {
  const auto& e = *ctx.energy;
  const double c_g = e.groundEdgeCost(core::Vec3::Zero(), core::Vec3::UnitX());
  const double c_f = e.flyingEdgeCost(core::Vec3::Zero(), core::Vec3::UnitX());
  bool moved = false;
  auto with = [&](int k, const core::Vec3& q) {
    core::Vec3 out[2] = {f.point(0), f.point(1)};
    out[k] = q;
    return tryMove(ctx, f, out) == Move::kApplied;
  };
  auto march = [&](int k, const core::Vec3& target) {
    const core::Vec3 p = f.point(k);
    const core::Vec3 u = horizontalUnit(target - p);
    if (u.isZero()) return;
    const double reach = std::hypot(target.x() - p.x(), target.y() - p.y());
    const double limit = slideLimit(ctx, p, u, f.surface[k], reach);
    for (const double t : {limit, 0.5 * limit}) {
      if (t < kMinSlide) break;
      if (with(k, p + t * u)) {
        moved = true;
        return;
      }
    }
  };
  // Tries q[k] + t v[k] for the ends in `ends`, stepping out along away[k] where the tangent
  // left the landing region.
  auto slideAlong = [&](const core::Vec3(&v)[2], const core::Vec3(&away)[2], double t,
                        const bool(&ends)[2]) {
    if (std::abs(t) < kMinSlide) return;
    const core::Vec3 base[2] = {f.point(0), f.point(1)};
    for (int step = 0; step <= 4; ++step) {
      core::Vec3 q[2] = {base[0], base[1]};
      bool landing = true;
      for (int k = 0; k < 2; ++k) {
        if (!ends[k]) continue;
        q[k] = base[k] + t * v[k] + (0.02 * step) * away[k];
        const RoadmapNode n = classifyPoint(ctx, q[k]);
        landing = landing && n.kind == NodeKind::kGround && n.surface == f.surface[k] && n.landing;
      }
      if (!landing) continue;
      moved |= tryMove(ctx, f, q) == Move::kApplied;
      return;
    }
  };
  for (int k = 0; k < 2; ++k) {
    if (f.movable(k)) march(k, f.point(1 - k));
  }
  for (int k = 0; k < 2; ++k) {
    if (!f.movable(k)) continue;
    // Copies on purpose: slideAlong() below moves the flight's end points.
    // NOLINTNEXTLINE(performance-unnecessary-copy-initialization)
    const core::Vec3 p = f.point(k);
    // NOLINTNEXTLINE(performance-unnecessary-copy-initialization)
    const core::Vec3 far = f.point(1 - k);
    const core::Vec3 from = f.neighbour(ctx, k);
    const core::Vec3 away = awayFromObstacles(ctx, p);
    if (away.isZero()) continue;
    const core::Vec3 v(-away.y(), away.x(), 0.0);
    const double reach = (far - p).norm();
    const double t = minimiseConvex(
        [&](double x) {
          const core::Vec3 q = p + x * v;
          return c_g * (q - from).norm() + c_f * std::hypot(far.x() - q.x(), far.y() - q.y());
        },
        -reach, reach);
    const core::Vec3 vs[2] = {k == 0 ? v : core::Vec3::Zero(), k == 1 ? v : core::Vec3::Zero()};
    const core::Vec3 aw[2] = {k == 0 ? away : core::Vec3::Zero(),
                              k == 1 ? away : core::Vec3::Zero()};
    const bool ends[2] = {k == 0, k == 1};
    slideAlong(vs, aw, t, ends);
  }
  if (f.movable(0) && f.movable(1)) {
    const core::Vec3 away[2] = {awayFromObstacles(ctx, f.point(0)),
                                awayFromObstacles(ctx, f.point(1))};
    if (!away[0].isZero()) {
      const core::Vec3 v(-away[0].y(), away[0].x(), 0.0);
      const core::Vec3 p[2] = {f.point(0), f.point(1)};
      const core::Vec3 from[2] = {f.neighbour(ctx, 0), f.neighbour(ctx, 1)};
      const double reach = (from[0] - p[0]).norm() + (from[1] - p[1]).norm();
      const double t = minimiseConvex(
          [&](double x) {
            return c_g * ((p[0] + x * v - from[0]).norm() + (p[1] + x * v - from[1]).norm());
          },
          -reach, reach);
      const core::Vec3 vs[2] = {v, v};
      const bool ends[2] = {true, true};
      slideAlong(vs, away, t, ends);
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (!f.movable(k)) continue;
    const auto& w = f.flight->waypoints;
    const core::Vec3 p = f.point(k);
    for (std::size_t i = 1; i < w.size(); ++i) {
      const core::Vec3& q = k == 0 ? w[i] : w[w.size() - 1 - i];
      if (std::hypot(q.x() - p.x(), q.y() - p.y()) > 0.05) {
        if (horizontalUnit(q - p).dot(horizontalUnit(f.point(1 - k) - p)) <
            std::cos(0.1) /* ~6 degrees */) {
          march(k, core::Vec3(q));
        }
        break;
      }
    }
  }
  return moved;
}

}  // namespace

std::vector<core::Vec3> ropeFlight(const MmPrmContext& ctx, const core::Vec3& a,
                                   const core::Vec3& b) {
  const core::Vec3 a_up = lifted(ctx, a), b_up = lifted(ctx, b);
  const auto& air = *ctx.air;
  if (air.motionValid(a_up, b_up)) return assemble(a, {a_up, b_up}, b);
  const core::Vec3 span(b_up.x() - a_up.x(), b_up.y() - a_up.y(), 0.0);
  const double length = span.norm();
  const double res = air.field().resolution();
  if (length < 1e-6) return {};
  const core::Vec3 u = span / length;
  const double top = flightCeiling(ctx);
  const double bottom = std::min(a_up.z(), b_up.z());
  if (top < bottom) return {};
  // Lowest clear altitude of each column along the line; the ends are the take-off points.
  const int n = std::max(2, static_cast<int>(std::ceil(length / (0.5 * res))));
  std::vector<double> s(n + 1), z(n + 1);
  s[0] = 0.0;
  z[0] = a_up.z();
  s[n] = length;
  z[n] = b_up.z();
  for (int i = 1; i < n; ++i) {
    s[i] = length * i / n;
    const core::Vec3 c = a_up + s[i] * u;
    z[i] = lowestClear(ctx, c.x(), c.y(), top, bottom);
    if (std::isnan(z[i])) return {};  // blocked up to the ceiling: not a flight in this plane
  }
  // The profile between two columns is not sampled, and it may rise steeply (the side of an
  // obstacle grown by the UAS radius): take each column as high as its neighbours, so that the
  // hull above column i and i + 1 clears both, and let the ends climb vertically to their
  // neighbour's height when that is higher than the take-off point.
  std::vector<double> top_z(n + 1);
  for (int i = 0; i <= n; ++i)
    top_z[i] = std::max({z[std::max(i - 1, 0)], z[i], z[std::min(i + 1, n)]});
  // Upper convex hull (monotone chain) of the dilated column tops: the shortest path above them.
  // Samples miss slivers of the clearance profile, so raise it by a small margin and validate
  // every leg, raising further when one fails.
  struct Pt {
    double s, z;
  };
  std::vector<Pt> hull;
  for (int round = 0; round < kMarginRounds; ++round) {
    const double margin = 0.25 * res * round;
    hull.clear();
    auto push = [&](Pt q) {
      while (hull.size() >= 2) {
        const Pt& o = hull[hull.size() - 2];
        const Pt& m = hull.back();
        if ((m.s - o.s) * (q.z - o.z) - (m.z - o.z) * (q.s - o.s) < 0.0) break;  // right turn
        hull.pop_back();
      }
      hull.push_back(q);
    };
    hull.push_back({0.0, z[0]});
    if (top_z[0] + margin > z[0] + 1e-9) hull.push_back({0.0, top_z[0] + margin});
    for (int i = 1; i < n; ++i)
      push({s[i], top_z[i] + margin});
    if (top_z[n] + margin > z[n] + 1e-9) push({length, top_z[n] + margin});
    push({length, z[n]});
    std::vector<core::Vec3> mid;
    mid.reserve(hull.size());
    for (const Pt& h : hull) {
      core::Vec3 p = a_up + h.s * u;
      p.z() = h.z;
      mid.push_back(p);
    }
    mid.front() = a_up;
    mid.back() = b_up;
    bool valid = true;
    for (std::size_t k = 1; k < mid.size() && valid; ++k)
      valid = air.motionValid(mid[k - 1], mid[k]);
    if (valid) return assemble(a, mid, b);
  }
  return {};
}

int refineModeSwitches(const MmPrmContext& ctx, MultiModalPlan& plan) {
  auto& segs = plan.segments;
  int moves = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (segs[i].mode != SegmentMode::kAir || segs[i].waypoints.size() < 2) continue;
    FlightEnds f;
    f.flight = &segs[i];
    // End k is movable when it is a landing spot between a morph and a drive.
    auto attach = [&](int k, std::size_t morph, std::size_t drive) {
      if (segs[morph].mode != SegmentMode::kTransition ||
          segs[drive].mode != SegmentMode::kGround || segs[drive].waypoints.size() < 2) {
        return;
      }
      const RoadmapNode n = classifyPoint(ctx, f.point(k));
      if (n.kind != NodeKind::kGround || !n.landing) return;
      f.drive[k] = &segs[drive];
      f.morph[k] = &segs[morph];
      f.surface[k] = n.surface;
      f.route[k] = segs[drive].waypoints;
    };
    if (i >= 2) attach(0, i - 1, i - 2);
    if (i + 2 < segs.size()) attach(1, i + 1, i + 2);
    if (!f.movable(0) && !f.movable(1)) continue;
    for (int round = 0; round < kRefineRounds && refineFlightEnds(ctx, f); ++round) {
    }
    moves += f.moves;
  }
  plan.computeTotals();
  return moves;
}

}  // namespace morphnav::planning
