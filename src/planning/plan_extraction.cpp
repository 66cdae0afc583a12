// From a multi-modal search result to plan segments, with per-mode shortcut smoothing.

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/clock.hpp"
#include "planning/multimodal_astar.hpp"

namespace morphnav::planning {
namespace {

using robot::LocomotionMode;

double polylineLength(const std::vector<core::Vec3>& pts) {
  double l = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    l += (pts[i] - pts[i - 1]).norm();
  return l;
}

double polylineEnergy(const robot::EnergyModel& e, const std::vector<core::Vec3>& pts, bool air) {
  double sum = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    sum += air ? e.flyingEdgeCost(pts[i - 1], pts[i]) : e.groundEdgeCost(pts[i - 1], pts[i]);
  }
  return sum;
}

// Greedy string pulling on pts[first..last] (inclusive) with `valid`.
template <typename Valid>
std::vector<core::Vec3> shortcut(const std::vector<core::Vec3>& pts, std::size_t first,
                                 std::size_t last, Valid valid) {
  std::vector<core::Vec3> out(pts.begin(), pts.begin() + static_cast<long>(first) + 1);
  std::size_t i = first;
  while (i < last) {
    std::size_t best = i + 1;
    for (std::size_t j = last; j > i + 1; --j) {
      if (valid(pts[i], pts[j])) {
        best = j;
        break;
      }
    }
    out.push_back(pts[best]);
    i = best;
  }
  out.insert(out.end(), pts.begin() + static_cast<long>(last) + 1, pts.end());
  return out;
}

// The point a flight leaves a landed end point from: its take-off point (the UAS sphere around
// a landed robot touches the surface; the landing-spot rule guarantees the column up to there).
core::Vec3 liftedStart(const MmPrmContext& ctx, const core::Vec3& p) {
  const RoadmapNode n = classifyPoint(ctx, p);
  if (n.kind == NodeKind::kGround) return n.position + core::Vec3(0, 0, takeoffHeight(ctx));
  return p;
}

// Flight energy is P_f/v_f per metre in any direction plus m g dz, so over a single obstacle the
// cheapest flight between two take-off points is the shortest "tent": straight to one crest
// point above the obstacle and straight down again. Searches crest points along the line
// (bisection on the altitude for each of 24 positions) and returns a -> a_up -> crest -> b_up ->
// b, or empty when none is clear below the ceiling.
std::vector<core::Vec3> tentProfile(const MmPrmContext& ctx, const core::Vec3& a,
                                    const core::Vec3& b) {
  const core::Vec3 a_up = liftedStart(ctx, a), b_up = liftedStart(ctx, b);
  const double ceiling = std::min(ctx.bounds.max.z() - ctx.air->radius(),
                                  ctx.ground_height + ctx.energy->profile().air.max_altitude);
  auto assemble = [&](const std::vector<core::Vec3>& mid) {
    std::vector<core::Vec3> out{a};
    for (const auto& p : mid) {
      if ((p - out.back()).norm() > 1e-9) out.push_back(p);
    }
    if ((b - out.back()).norm() > 1e-9) out.push_back(b);
    return out;
  };
  if (ctx.air->motionValid(a_up, b_up)) return assemble({a_up, b_up});
  auto clear = [&](const core::Vec3& c) {
    return ctx.air->motionValid(a_up, c) && ctx.air->motionValid(c, b_up);
  };
  std::vector<core::Vec3> best;
  double best_len = std::numeric_limits<double>::infinity();
  constexpr int kPositions = 24;
  for (int k = 1; k < kPositions; ++k) {
    const double t = static_cast<double>(k) / kPositions;
    core::Vec3 c = a_up + t * (b_up - a_up);
    c.z() = ceiling;
    if (!clear(c)) continue;
    double lo = std::min(a_up.z(), b_up.z()), hi = ceiling;
    for (int it = 0; it < 8; ++it) {
      c.z() = 0.5 * (lo + hi);
      (clear(c) ? hi : lo) = c.z();
    }
    c.z() = hi;
    const double len = (c - a_up).norm() + (b_up - c).norm();
    if (len < best_len) {
      best_len = len;
      best = {a_up, c, b_up};
    }
  }
  return best.empty() ? best : assemble(best);
}

void smoothSegment(const MmPrmContext& ctx, PlanSegment& seg) {
  const auto& e = *ctx.energy;
  if (seg.waypoints.size() < 3) return;
  std::vector<core::Vec3> candidate;
  if (seg.mode == SegmentMode::kGround) {
    candidate = shortcut(
        seg.waypoints, 0, seg.waypoints.size() - 1,
        [&](const core::Vec3& a, const core::Vec3& b) { return ctx.ground->motionValid(a, b); });
  } else {
    // Keep the vertical take-off and landing legs; pull the string between them.
    const std::size_t first = seg.waypoints.size() > 3 ? 1 : 0;
    const std::size_t last = seg.waypoints.size() - (seg.waypoints.size() > 3 ? 2 : 1);
    candidate = shortcut(seg.waypoints, first, last, [&](const core::Vec3& a, const core::Vec3& b) {
      return ctx.air->motionValid(a, b);
    });
  }
  const bool air = seg.mode == SegmentMode::kAir;
  double energy = polylineEnergy(e, candidate, air);
  if (air) {
    // Try the shortest single-crest flight between the segment's end points.
    auto profile = tentProfile(ctx, seg.waypoints.front(), seg.waypoints.back());
    if (!profile.empty()) {
      const double pe = polylineEnergy(e, profile, true);
      if (pe < energy) {
        candidate = std::move(profile);
        energy = pe;
      }
    }
  }
  if (energy <= seg.energy_j + 1e-9) {
    seg.waypoints = std::move(candidate);
    seg.energy_j = energy;
    seg.length_m = polylineLength(seg.waypoints);
  }
}

}  // namespace

MultiModalPlan extractPlan(const QueryGraph& graph, const MultiModalSearch& search, bool smooth) {
  MultiModalPlan plan;
  plan.expansions = search.expansions;
  if (!search.found) {
    plan.reason = "no_path";
    return plan;
  }
  const MmPrmContext& ctx = graph.context();
  const double up = takeoffHeight(ctx);
  auto airPoint = [&](const RoadmapNode& n) {
    return n.kind == NodeKind::kAir ? n.position : core::Vec3(n.position + core::Vec3(0, 0, up));
  };
  const auto& states = search.states;
  for (std::size_t k = 0; k + 1 < states.size(); ++k) {
    const auto [na, air_a] = states[k];
    const auto [nb, air_b] = states[k + 1];
    const RoadmapNode& a = graph.node(na);
    const RoadmapNode& b = graph.node(nb);
    if (na == nb && air_a != air_b) {
      PlanSegment t;
      t.mode = SegmentMode::kTransition;
      t.waypoints = {a.position};
      t.morph_to = air_b ? LocomotionMode::kAir : LocomotionMode::kGround;
      t.energy_j = ctx.energy->transitionCost(
          air_a ? LocomotionMode::kAir : LocomotionMode::kGround, t.morph_to);
      plan.segments.push_back(t);
      continue;
    }
    const SegmentMode mode = air_a ? SegmentMode::kAir : SegmentMode::kGround;
    if (plan.segments.empty() || plan.segments.back().mode != mode) {
      PlanSegment s;
      s.mode = mode;
      s.waypoints.push_back(a.position);
      plan.segments.push_back(s);
    }
    PlanSegment& s = plan.segments.back();
    if (mode == SegmentMode::kGround) {
      s.waypoints.push_back(b.position);
      s.energy_j += driveCost(ctx, a, b);
    } else {
      const core::Vec3 pa = airPoint(a);
      if ((s.waypoints.back() - pa).norm() > 1e-9) s.waypoints.push_back(pa);
      s.waypoints.push_back(airPoint(b));
      if (b.kind == NodeKind::kGround) s.waypoints.push_back(b.position);
      s.energy_j += flightCost(ctx, a, b);
    }
  }
  for (auto& s : plan.segments) {
    s.length_m = polylineLength(s.waypoints);
    if (smooth && s.mode != SegmentMode::kTransition) smoothSegment(ctx, s);
  }
  plan.feasible = true;
  plan.computeTotals();
  return plan;
}

MultiModalPlan planMultiModal(const Roadmap& roadmap, const MmPrmContext& ctx,
                              const MultiModalQuery& query, bool smooth,
                              const RoadmapLandmarks* landmarks) {
  const core::RealClock stopwatch;  // measures computation time only
  MultiModalPlan plan;
  try {
    const QueryGraph graph(roadmap, ctx, query, landmarks);
    plan = extractPlan(graph, searchMultiModal(graph, query), smooth);
  } catch (const std::invalid_argument& e) {
    plan.feasible = false;
    plan.reason = e.what();
  }
  plan.plan_time_ms = stopwatch.now() * 1e3;
  return plan;
}

}  // namespace morphnav::planning
