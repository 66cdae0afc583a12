#include "planning/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace morphnav::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Exact costs from one state to every state of the roadmap graph (Dijkstra).
std::vector<double> costsFrom(const Roadmap& r, double to_uas, double to_ugv,
                              std::uint32_t source) {
  const std::size_t n = r.size() * 2;
  std::vector<double> d(n, kInf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    // Plain copies, not structured bindings: the lambda below captures them.
    const double du = open.top().first;
    const std::uint32_t u = open.top().second;
    open.pop();
    if (du > d[u]) continue;
    forEachRoadmapTransition(r, to_uas, to_ugv, u / 2, u % 2 != 0,
                             [&](std::uint32_t to, bool air, double c) {
                               const std::uint32_t v = to * 2 + (air ? 1u : 0u);
                               if (du + c < d[v]) {
                                 d[v] = du + c;
                                 open.push({d[v], v});
                               }
                             });
  }
  return d;
}

}  // namespace

RoadmapLandmarks RoadmapLandmarks::build(const Roadmap& roadmap, const MmPrmContext& ctx,
                                         int count) {
  RoadmapLandmarks out;
  std::vector<std::uint32_t> spots;
  for (std::uint32_t i = 0; i < roadmap.size(); ++i) {
    if (roadmap.nodes[i].kind == NodeKind::kGround && roadmap.nodes[i].landing) spots.push_back(i);
  }
  if (count <= 0 || spots.empty()) return out;
  // Farthest-point selection in cost space: each next landmark is the landing spot whose cost
  // from every landmark so far is largest (unreachable spots are skipped), so landmarks spread
  // over the periphery *and* behind costly barriers (inside an enclosure only reached by air),
  // which makes d(L, goal) - d(L, s) tight for more queries than a Euclidean spread. The first
  // is the spot farthest (Euclidean) from an arbitrary one. Sequential: each choice needs the
  // previous Dijkstra runs.
  const double to_uas =
      ctx.energy->transitionCost(robot::LocomotionMode::kGround, robot::LocomotionMode::kAir);
  const double to_ugv =
      ctx.energy->transitionCost(robot::LocomotionMode::kAir, robot::LocomotionMode::kGround);
  std::size_t next = 0;
  {
    const core::Vec3& p0 = roadmap.nodes[spots[0]].position;
    double far = -1.0;
    for (std::size_t i = 0; i < spots.size(); ++i) {
      const double d = (roadmap.nodes[spots[i]].position - p0).norm();
      if (d > far) {
        far = d;
        next = i;
      }
    }
  }
  std::vector<std::vector<double>> columns;  // columns[k][state]
  std::vector<double> nearest(spots.size(), kInf);
  while (static_cast<int>(columns.size()) < std::min<int>(count, static_cast<int>(spots.size()))) {
    out.landmarks_.push_back(spots[next] * 2);  // ground mode
    columns.push_back(costsFrom(roadmap, to_uas, to_ugv, out.landmarks_.back()));
    double far = 0.0;
    for (std::size_t i = 0; i < spots.size(); ++i) {
      const double d = columns.back()[std::size_t(spots[i]) * 2];
      if (std::isfinite(d)) nearest[i] = std::min(nearest[i], d);
      if (std::isfinite(nearest[i]) && nearest[i] > far) {
        far = nearest[i];
        next = i;
      }
    }
    if (far <= 0.0) break;  // every reachable spot is a landmark already
  }
  out.states_ = roadmap.size() * 2;
  const std::size_t kc = columns.size();
  out.from_.resize(out.states_ * kc);
  for (std::size_t st = 0; st < out.states_; ++st) {
    for (std::size_t k = 0; k < kc; ++k)
      out.from_[st * kc + k] = columns[k][st];
  }
  return out;
}

double RoadmapLandmarks::bound(const std::vector<double>& goal_cost, std::uint32_t s) const {
  const std::size_t k_count = landmarks_.size();
  const double* row = from_.data() + static_cast<std::size_t>(s) * k_count;
  double best = 0.0;
  for (std::size_t k = 0; k < k_count; ++k) {
    // Unreachable from L (infinite row entry) or L never reaches the goal: no information.
    if (std::isfinite(row[k]) && std::isfinite(goal_cost[k])) {
      best = std::max(best, goal_cost[k] - row[k]);
    }
  }
  return best;
}

}  // namespace morphnav::planning
