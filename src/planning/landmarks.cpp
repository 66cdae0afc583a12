#include "planning/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <thread>

namespace morphnav::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Dijkstra from one state over the roadmap graph; writes column k of the state-major table.
void dijkstraInto(const Roadmap& r, double to_uas, double to_ugv, std::uint32_t source, int k,
                  int count, std::vector<double>& table) {
  const std::size_t n = r.size() * 2;
  std::vector<double> d(n, kInf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [du, u] = open.top();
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
  for (std::size_t s = 0; s < n; ++s)
    table[s * static_cast<std::size_t>(count) + static_cast<std::size_t>(k)] = d[s];
}

}  // namespace

RoadmapLandmarks RoadmapLandmarks::build(const Roadmap& roadmap, const MmPrmContext& ctx, int count,
                                         int threads) {
  RoadmapLandmarks out;
  std::vector<std::uint32_t> spots;
  for (std::uint32_t i = 0; i < roadmap.size(); ++i) {
    if (roadmap.nodes[i].kind == NodeKind::kGround && roadmap.nodes[i].landing) spots.push_back(i);
  }
  if (count <= 0 || spots.empty()) return out;
  // Farthest-point selection: landmarks on the periphery make d(L, goal) - d(L, s) tight for the
  // states between a landmark and the goal. Starts from the spot farthest from the first one.
  std::vector<double> nearest(spots.size(), kInf);
  auto farthest = [&]() {
    std::size_t best = 0;
    for (std::size_t i = 1; i < spots.size(); ++i) {
      if (nearest[i] > nearest[best]) best = i;
    }
    return best;
  };
  auto add = [&](std::size_t idx) {
    const core::Vec3& p = roadmap.nodes[spots[idx]].position;
    for (std::size_t i = 0; i < spots.size(); ++i)
      nearest[i] = std::min(nearest[i], (roadmap.nodes[spots[i]].position - p).norm());
    out.landmarks_.push_back(spots[idx] * 2);  // ground mode
  };
  {
    const core::Vec3& p0 = roadmap.nodes[spots[0]].position;
    for (std::size_t i = 0; i < spots.size(); ++i)
      nearest[i] = (roadmap.nodes[spots[i]].position - p0).norm();
    add(farthest());
  }
  while (out.count() < std::min<int>(count, static_cast<int>(spots.size()))) {
    const std::size_t next = farthest();
    if (nearest[next] <= 0.0) break;
    add(next);
  }
  out.states_ = roadmap.size() * 2;
  const int k_count = out.count();
  out.from_.assign(out.states_ * static_cast<std::size_t>(k_count), kInf);
  const double to_uas =
      ctx.energy->transitionCost(robot::LocomotionMode::kGround, robot::LocomotionMode::kAir);
  const double to_ugv =
      ctx.energy->transitionCost(robot::LocomotionMode::kAir, robot::LocomotionMode::kGround);
  threads = std::clamp(threads, 1, k_count);
  auto work = [&](int t) {
    for (int k = t; k < k_count; k += threads)
      dijkstraInto(roadmap, to_uas, to_ugv, out.landmarks_[static_cast<std::size_t>(k)], k, k_count,
                   out.from_);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool)
    th.join();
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
