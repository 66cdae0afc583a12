#pragma once
// ALT landmarks for the multi-modal A* (Goldberg & Harrelson, "Computing the shortest path:
// A* search meets graph theory", SODA 2005): exact costs from a few landmark states to every
// (node, mode) state of the roadmap, computed once per roadmap. For a query,
// d(L, goal) - d(L, s) <= d(s, goal) by the triangle inequality, so
//   h_ALT(s) = max over landmarks of (d(L, goal) - d(L, s))
// is admissible and consistent, and its maximum with the energy model's bound stays so.
//
// Why: the energy model's bound sees a straight drive to the goal; when the goal can only be
// reached by flying (cast_arena's closed enclosure) the search would otherwise settle the whole
// ground layer before paying for the flight. The landmark bound already contains the flight.
// Cost: `count` Dijkstra runs over the roadmap at build time, one after the other (~2.7 ms each
// at 5k nodes, ~45 ms for the default 16), and count × 2N doubles of memory (1.2 MB at 5k
// nodes); per query, one pass over the goal's in-edges and `count` reads per evaluated state
// (the table is state-major: a state's row is two cache lines).

#include <cstdint>
#include <vector>

#include "planning/mm_prm.hpp"

namespace morphnav::planning {

/// Calls fn(to_node, to_mode_is_air, cost) for every transition of the roadmap graph out of
/// (node, mode): a morph at a landing spot, then the mode's edges.
template <typename Fn>
void forEachRoadmapTransition(const Roadmap& roadmap, double morph_to_uas, double morph_to_ugv,
                              std::uint32_t node, bool air, Fn&& fn) {
  const RoadmapNode& n = roadmap.nodes[node];
  if (n.kind == NodeKind::kGround && n.landing) fn(node, !air, air ? morph_to_ugv : morph_to_uas);
  const auto& adj = roadmap.adjacency(air);
  for (const Roadmap::ModeEdge* e = adj.begin(node); e != adj.end(node); ++e)
    fn(e->to, air, static_cast<double>(e->cost));
}

class RoadmapLandmarks {
 public:
  RoadmapLandmarks() = default;
  /// Chooses up to `count` landmarks (farthest-point spread in cost space over the ground
  /// landing spots, each in ground mode) and runs one Dijkstra from each.
  static RoadmapLandmarks build(const Roadmap& roadmap, const MmPrmContext& ctx, int count);

  int count() const { return static_cast<int>(landmarks_.size()); }
  bool empty() const { return landmarks_.empty(); }
  /// Number of roadmap states (2 per node) the table was built for.
  std::size_t stateCount() const { return states_; }
  /// Landmark k's state (node * 2 + air).
  std::uint32_t landmark(int k) const { return landmarks_[static_cast<std::size_t>(k)]; }
  /// Exact cost from landmark k to roadmap state s; infinity when unreachable.
  double cost(int k, std::uint32_t s) const {
    return from_[static_cast<std::size_t>(s) * landmarks_.size() + static_cast<std::size_t>(k)];
  }
  /// max_k (goal_cost[k] - cost(k, s)) over the landmarks that reach both; 0 when none does.
  double bound(const std::vector<double>& goal_cost, std::uint32_t s) const;

 private:
  std::vector<std::uint32_t> landmarks_;
  std::size_t states_ = 0;
  std::vector<double> from_;  // state-major: from_[s * count + k]
};

}  // namespace morphnav::planning
