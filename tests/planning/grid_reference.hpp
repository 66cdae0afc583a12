#pragma once
// Independent references for the grid planner: the same graph (8-connected, no corner cutting,
// edge cost into b = step * (1 + w * c(b) / 252)) built as an explicit adjacency list, searched
// by a textbook Dijkstra and by boost::astar_search.

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/astar_search.hpp>

#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "mapping/costmap_2d.hpp"

namespace morphnav::testutil {

struct GridGraph {
  int nx = 0, ny = 0;
  double res = 0.05;
  std::vector<std::vector<std::pair<int, double>>> adj;
};

inline bool refTraversable(std::uint8_t c) {
  return c < 253;
}

inline GridGraph buildGridGraph(const mapping::Costmap2D& map, double weight) {
  GridGraph g;
  g.nx = map.sizeX();
  g.ny = map.sizeY();
  g.res = map.resolution();
  g.adj.resize(map.cellCount());
  auto free = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < g.nx && y < g.ny && refTraversable(map.cost(x, y));
  };
  for (int y = 0; y < g.ny; ++y) {
    for (int x = 0; x < g.nx; ++x) {
      if (!free(x, y)) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || !free(x + dx, y + dy)) continue;
          if (dx != 0 && dy != 0 && (!free(x + dx, y) || !free(x, y + dy))) continue;
          const double step = (dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0;
          const double c = map.cost(x + dx, y + dy);
          g.adj[static_cast<std::size_t>(y * g.nx + x)].push_back(
              {(y + dy) * g.nx + x + dx, step * g.res * (1.0 + weight * c / 252.0)});
        }
      }
    }
  }
  return g;
}

/// Dijkstra from `s`; returns the distance to `t` (infinity when unreachable).
inline double dijkstra(const GridGraph& g, int s, int t) {
  std::vector<double> dist(g.adj.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  dist[static_cast<std::size_t>(s)] = 0.0;
  pq.push({0.0, s});
  while (!pq.empty()) {
    auto [d, u] = pq.top();
    pq.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    if (u == t) return d;
    for (auto [v, w] : g.adj[static_cast<std::size_t>(u)]) {
      if (d + w < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = d + w;
        pq.push({d + w, v});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

using BoostGraph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                          boost::property<boost::edge_weight_t, double>>;

inline BoostGraph toBoost(const GridGraph& g) {
  BoostGraph bg(g.adj.size());
  for (std::size_t u = 0; u < g.adj.size(); ++u) {
    for (auto [v, w] : g.adj[u])
      boost::add_edge(u, static_cast<std::size_t>(v), w, bg);
  }
  return bg;
}

struct BoostFound {};

class OctileHeuristic : public boost::astar_heuristic<BoostGraph, double> {
 public:
  OctileHeuristic(int nx, int goal, double res)
      : nx_(nx), gx_(goal % nx), gy_(goal / nx), res_(res) {}
  double operator()(std::size_t v) const {
    const int dx = std::abs(static_cast<int>(v) % nx_ - gx_);
    const int dy = std::abs(static_cast<int>(v) / nx_ - gy_);
    return res_ * (std::max(dx, dy) - std::min(dx, dy) + std::sqrt(2.0) * std::min(dx, dy));
  }

 private:
  int nx_, gx_, gy_;
  double res_;
};

class GoalVisitor : public boost::default_astar_visitor {
 public:
  explicit GoalVisitor(std::size_t goal) : goal_(goal) {}
  void examine_vertex(std::size_t u, const BoostGraph&) const {
    if (u == goal_) throw BoostFound{};
  }

 private:
  std::size_t goal_;
};

/// boost::astar_search with the octile heuristic; distance to `t` (infinity when unreachable).
/// `dist` / `pred` are caller-provided so a benchmark can reuse them.
inline double boostAstar(const BoostGraph& bg, int nx, double res, int s, int t,
                         std::vector<double>& dist, std::vector<std::size_t>& pred) {
  dist.assign(boost::num_vertices(bg), std::numeric_limits<double>::infinity());
  pred.resize(boost::num_vertices(bg));
  try {
    boost::astar_search(bg, static_cast<std::size_t>(s), OctileHeuristic(nx, t, res),
                        boost::predecessor_map(pred.data())
                            .distance_map(dist.data())
                            .visitor(GoalVisitor(static_cast<std::size_t>(t))));
  } catch (const BoostFound&) {
    return dist[static_cast<std::size_t>(t)];
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace morphnav::testutil
