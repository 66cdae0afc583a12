// `morphnav bench ground`: grid A* vs boost::astar_search on the same graph, costs and
// heuristic (400x400 and 1000x1000, clutter and maze), and the DWA cycle time at 20 x 20 samples.

#include <random>

#include "bench/bench_result.hpp"
#include "control/dwa_local_planner.hpp"
#include "grid_reference.hpp"
#include "planning/grid_astar.hpp"
#include "planning/grid_path_smoother.hpp"
#include "support/random_costmaps.hpp"

namespace morphnav::bench {
namespace {

struct Query {
  planning::GridCell s, t;
};

std::vector<Query> connectedQueries(const mapping::Costmap2D& map, int count, std::uint32_t seed) {
  planning::GridAStar probe;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(0, map.sizeX() - 1), uy(0, map.sizeY() - 1);
  std::vector<Query> out;
  while (static_cast<int>(out.size()) < count) {
    const planning::GridCell s{ux(rng), uy(rng)}, t{ux(rng), uy(rng)};
    if (map.cost(s.x, s.y) >= 253 || map.cost(t.x, t.y) >= 253) continue;
    // Far-apart pairs only: the hard queries.
    if (std::hypot(s.x - t.x, s.y - t.y) < 0.5 * map.sizeX()) continue;
    if (probe.planCells(map, s, t).ok()) out.push_back({s, t});
  }
  return out;
}

BenchResult astarVsBoost(const std::string& name, const mapping::Costmap2D& map) {
  planning::GridAStar ours;
  const auto graph = testutil::buildGridGraph(map, ours.params().cost_weight);
  const auto bg = testutil::toBoost(graph);
  const auto queries = connectedQueries(map, 10, 7);
  std::vector<double> dist;
  std::vector<std::size_t> pred;
  double ours_total = 0.0, peer_total = 0.0, worst = 0.0, max_rel_diff = 0.0;
  std::size_t expansions = 0;
  for (const auto& q : queries) {
    planning::GridPlanResult r;
    const double t_ours = timeMs([&] { r = ours.planCells(map, q.s, q.t); });
    double peer_cost = 0.0;
    const int si = q.s.y * map.sizeX() + q.s.x, ti = q.t.y * map.sizeX() + q.t.x;
    const double t_peer = timeMs([&] {
      peer_cost = testutil::boostAstar(bg, map.sizeX(), map.resolution(), si, ti, dist, pred);
    });
    ours_total += t_ours;
    peer_total += t_peer;
    worst = std::max(worst, t_ours);
    expansions += r.expansions;
    max_rel_diff = std::max(max_rel_diff, std::abs(r.cost - peer_cost) / peer_cost);
  }
  BenchResult b;
  b.name = name;
  b.ours_ms = ours_total / queries.size();
  b.peer = "boost::astar_search (Boost Graph, adjacency_list)";
  b.peer_ms = peer_total / queries.size();
  b.extra = {{"queries", queries.size()},
             {"worst_ours_ms", worst},
             {"mean_expansions", static_cast<double>(expansions) / queries.size()},
             {"max_relative_cost_difference", max_rel_diff},
             {"cells", map.cellCount()}};
  return b;
}

BenchResult dwaCycle() {
  const robot::BoxSize ugv{0.70, 0.35, 0.35};
  auto map = testutil::clutterCostmap(200, 200, 0.06, 3, 0.05);
  for (std::size_t i = 0; i < map.cellCount(); ++i) {
    if (map.data()[i] != mapping::kLethalObstacle) map.data()[i] = 0;
  }
  testutil::inflateBruteForce(map, ugv.inscribedRadius(), 0.55, 5.0);
  const control::FootprintChecker fp(ugv, 0.05,
                                     control::InflationShape{ugv.inscribedRadius(), 0.55, 5.0});
  planning::GridAStar astar;
  const auto plan = astar.plan(map, {0.6, 0.6}, {9.3, 9.3});
  planning::SmoothingParams sp;
  sp.output_spacing_m = 0.1;
  control::DwaLocalPlanner dwa({}, robot::GroundLimits{}, fp);
  const auto path = planning::smoothGridPath(astar, map, plan, sp);
  dwa.setPath(path);
  // Evaluate cycles at poses along the path, moving at cruise speed.
  int cycles = 0;
  const double ms = timeMs(
      [&] {
        for (std::size_t i = 0; i + 5 < path.size(); i += 3) {
          const core::Vec2 d = path[i + 5] - path[i];
          dwa.computeVelocity(map, {path[i].x(), path[i].y(), std::atan2(d.y(), d.x())}, {0.4, 0.0},
                              0.1 * static_cast<double>(i));
          ++cycles;
        }
      },
      1);
  BenchResult b;
  b.name = "dwa_cycle_20x20";
  b.ours_ms = ms / cycles;
  b.extra = {{"cycles", cycles}, {"samples_per_cycle", 400}};
  return b;
}

}  // namespace

std::vector<BenchResult> runGroundBench() {
  std::vector<BenchResult> out;
  out.push_back(
      astarVsBoost("astar_400x400_clutter", testutil::clutterCostmap(400, 400, 0.12, 11)));
  out.push_back(astarVsBoost("astar_400x400_maze", testutil::mazeCostmap(40, 40, 9, 12)));
  out.push_back(
      astarVsBoost("astar_1000x1000_clutter", testutil::clutterCostmap(1000, 1000, 0.12, 13)));
  out.push_back(astarVsBoost("astar_1000x1000_maze", testutil::mazeCostmap(100, 100, 9, 14)));
  out.push_back(dwaCycle());
  return out;
}

}  // namespace morphnav::bench
