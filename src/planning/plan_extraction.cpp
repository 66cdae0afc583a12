// From a multi-modal search result to plan segments; with smoothing, per-segment shortcuts and
// the rope flight profile, then the continuous refinement of the take-off and landing points
// (plan_refinement.hpp).

#include <cmath>
#include <stdexcept>

#include "core/clock.hpp"
#include "planning/multimodal_astar.hpp"
#include "planning/plan_refinement.hpp"

namespace morphnav::planning {
namespace {

using robot::LocomotionMode;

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
    // Try the shortest flight in the vertical plane between the segment's end points.
    auto profile = ropeFlight(ctx, seg.waypoints.front(), seg.waypoints.back());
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
  for (auto& s : plan.segments)
    s.length_m = polylineLength(s.waypoints);
  if (smooth) {
    for (auto& s : plan.segments) {
      if (s.mode == SegmentMode::kAir) smoothSegment(ctx, s);
    }
    // Mode-switch points move on the drives of the graph path (more room to re-route than on
    // their shortcuts); the drives are shortcut after.
    refineModeSwitches(ctx, plan);
    for (auto& s : plan.segments) {
      if (s.mode == SegmentMode::kGround) smoothSegment(ctx, s);
    }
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

MultiModalPlan planMultiModalLazy(Roadmap& roadmap, const MmPrmContext& ctx,
                                  const MultiModalQuery& query, bool smooth,
                                  const RoadmapLandmarks* landmarks, MultiModalSearch* search) {
  if (!roadmap.hasLazyFlags()) return planMultiModal(roadmap, ctx, query, smooth, landmarks);
  const core::RealClock stopwatch;  // measures computation time only
  MultiModalPlan plan;
  try {
    const QueryGraph graph(roadmap, ctx, query, landmarks);
    const MultiModalSearch found = searchMultiModalLazy(graph, query, roadmap);
    if (search != nullptr) *search = found;
    plan = extractPlan(graph, found, smooth);
  } catch (const std::invalid_argument& e) {
    plan.feasible = false;
    plan.reason = e.what();
  }
  plan.plan_time_ms = stopwatch.now() * 1e3;
  return plan;
}

}  // namespace morphnav::planning
