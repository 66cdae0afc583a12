#pragma once
// Multi-modal A* over the MM-PRM (Sihite et al., Sec. III-B-2): states are (node, mode); at a
// ground node that is a landing spot the robot may morph (cost C_t of that direction, counted
// in N_t); ground edges cost C_g, flying edges C_f. f = g + h with the energy model's
// admissible and consistent heuristic (robot::EnergyModel::heuristic, the corrected form of
// the paper's drive-straight + fly-vertically bound), plus one morph when the goal's required
// mode differs from the state's, and, when the roadmap has landmarks, the larger ALT bound
// (planning/landmarks.hpp).

#include <functional>
#include <memory>
#include <optional>

#include "planning/landmarks.hpp"
#include "planning/mm_prm.hpp"
#include "planning/multimodal_plan.hpp"

namespace morphnav::planning {

enum class GoalMode { kAny, kGround, kAir };

struct MultiModalQuery {
  core::Vec3 start = core::Vec3::Zero();
  robot::LocomotionMode start_mode = robot::LocomotionMode::kGround;
  core::Vec3 goal = core::Vec3::Zero();
  GoalMode goal_mode = GoalMode::kAny;
};

/// The roadmap plus a query's start and goal nodes, connected within the radius.
class QueryGraph {
 public:
  /// Throws std::invalid_argument naming the problem when start or goal is not a valid state.
  /// `landmarks` (optional, built for this roadmap) tightens the heuristic.
  QueryGraph(const Roadmap& roadmap, const MmPrmContext& ctx, const MultiModalQuery& query,
             const RoadmapLandmarks* landmarks = nullptr);

  std::size_t nodeCount() const { return roadmap_->size() + 2; }
  std::uint32_t startNode() const { return static_cast<std::uint32_t>(roadmap_->size()); }
  std::uint32_t goalNode() const { return static_cast<std::uint32_t>(roadmap_->size() + 1); }
  const RoadmapNode& node(std::uint32_t i) const {
    return i < roadmap_->size() ? roadmap_->nodes[i] : extra_[i - roadmap_->size()];
  }
  /// Calls fn(to_node, to_mode_is_air, cost) for every transition out of (node, mode).
  /// A template so the search's relaxation inlines (it runs ~200 times per expansion).
  template <typename Fn>
  void forEachEdge(std::uint32_t node, bool air, Fn&& fn) const {
    auto visit = [&](const RoadmapEdge& e) {
      const float c = air ? e.air_cost : e.ground_cost;
      if (c != kNoEdge) fn(e.to, air, static_cast<double>(c));
    };
    if (node < roadmap_->size()) {
      forEachRoadmapTransition(*roadmap_, morph_to_uas_, morph_to_ugv_, node, air, fn);
      for (std::uint32_t k = into_offsets_[node]; k < into_offsets_[node + 1]; ++k) {
        visit(into_extra_[k].second);
      }
      return;
    }
    const RoadmapNode& n = this->node(node);
    if (n.kind == NodeKind::kGround && n.landing)
      fn(node, !air, air ? morph_to_ugv_ : morph_to_uas_);
    if (node == startNode()) {
      for (const auto& e : extra_edges_[0])
        visit(e);
    }
  }
  /// forEachEdge() with each roadmap edge's index in its mode's CSR arrays
  /// (kNotRoadmapEdge for morphs and the query's own edges): fn(to, to_air, cost, index).
  /// For the lazy search, which validates edges as it uses them; edges found invalid
  /// (kNoEdge) are skipped.
  static constexpr std::size_t kNotRoadmapEdge = ~std::size_t{0};
  template <typename Fn>
  void forEachEdgeIndexed(std::uint32_t node, bool air, Fn&& fn) const {
    if (node >= roadmap_->size()) {
      forEachEdge(node, air, [&](std::uint32_t to, bool to_air, double c) {
        fn(to, to_air, c, kNotRoadmapEdge);
      });
      return;
    }
    const RoadmapNode& n = roadmap_->nodes[node];
    if (n.kind == NodeKind::kGround && n.landing)
      fn(node, !air, air ? morph_to_ugv_ : morph_to_uas_, kNotRoadmapEdge);
    const Roadmap::ModeAdjacency& adj = roadmap_->adjacency(air);
    for (std::size_t e = adj.offsets[node]; e < adj.offsets[node] + adj.degree(node); ++e) {
      if (adj.edges[e].cost != kNoEdge) fn(adj.edges[e].to, air, double(adj.edges[e].cost), e);
    }
    for (std::uint32_t k = into_offsets_[node]; k < into_offsets_[node + 1]; ++k) {
      const RoadmapEdge& e = into_extra_[k].second;
      const float c = air ? e.air_cost : e.ground_cost;
      if (c != kNoEdge) fn(e.to, air, static_cast<double>(c), kNotRoadmapEdge);
    }
  }
  const Roadmap& roadmap() const { return *roadmap_; }
  const MmPrmContext& context() const { return *ctx_; }
  /// The ALT bound of a state (0 without landmarks, for the start and for the goal).
  double landmarkBound(std::uint32_t node, bool air) const {
    if (landmarks_ == nullptr || node >= roadmap_->size()) return 0.0;
    return landmarks_->bound(goal_cost_, node * 2 + (air ? 1u : 0u));
  }

 private:
  const Roadmap* roadmap_;
  const MmPrmContext* ctx_;
  RoadmapNode extra_[2];
  std::vector<RoadmapEdge> extra_edges_[2];                        // out of start / goal
  std::vector<std::pair<std::uint32_t, RoadmapEdge>> into_extra_;  // roadmap node -> start/goal
  std::vector<std::uint32_t> into_offsets_;  // CSR over into_extra_ by roadmap node
  double morph_to_uas_ = 0.0, morph_to_ugv_ = 0.0;
  const RoadmapLandmarks* landmarks_ = nullptr;
  std::vector<double> goal_cost_;  // per landmark: exact cost to the goal in an accepted mode
};

struct MultiModalSearch {
  bool found = false;
  double cost = 0.0;
  std::vector<std::pair<std::uint32_t, bool>> states;  ///< (node, air) from start to goal
  std::size_t expansions = 0;
  std::size_t edges_validated = 0;  ///< lazy search: edges whose motion it checked
  std::size_t edges_invalid = 0;    ///< of those, found invalid (dropped from the roadmap)
};

/// A* from (start, start_mode) to the goal node in an accepted mode. `use_heuristic` = false
/// gives Dijkstra (for tests and the oracle comparison).
MultiModalSearch searchMultiModal(const QueryGraph& graph, const MultiModalQuery& query,
                                  bool use_heuristic = true);

/// A* on a lazy roadmap (MmPrmParams::lazy_edges), `graph` built over `roadmap`, after Lazy
/// Weighted A* (Cohen, Phillips & Likhachev 2014): an arrival is pushed with its unchecked
/// edge, and the edge's motion is validated only when that arrival is popped, so only the
/// edges into expanded states get checked. An invalid one is dropped from the roadmap and its
/// state is re-offered from its best closed predecessor (the arrivals a dead one had
/// suppressed; roadmap edges come in pairs, so the predecessors are the state's row). Same
/// cost as searchMultiModal on the validated roadmap: every state closes through a valid
/// edge with its optimal g.
MultiModalSearch searchMultiModalLazy(const QueryGraph& graph, const MultiModalQuery& query,
                                      Roadmap& roadmap);

/// The heuristic of a state, as the search uses it.
double multiModalHeuristic(const QueryGraph& graph, const MultiModalQuery& query,
                           std::uint32_t node, bool air);

/// Turns a search result into segments; with `smooth`, shortcuts inside each drive or flight
/// segment that stay valid and do not cost more.
MultiModalPlan extractPlan(const QueryGraph& graph, const MultiModalSearch& search, bool smooth);

/// Plans one query end to end (graph, search, extraction); infeasible plans carry the reason.
MultiModalPlan planMultiModal(const Roadmap& roadmap, const MmPrmContext& ctx,
                              const MultiModalQuery& query, bool smooth = true,
                              const RoadmapLandmarks* landmarks = nullptr);

/// The same on a lazy roadmap (MmPrmParams::lazy_edges) with searchMultiModalLazy, which
/// validates the edges it needs in place. The plan equals the eager roadmap's: every edge
/// the eager build keeps is in the lazy graph at the same cost, and the lazy graph only loses
/// invalid ones. Landmarks built on the lazy graph stay admissible and consistent (its costs
/// only rise as edges drop). On a roadmap without lazy flags it is planMultiModal.
/// `search` (optional) receives the search's counts.
MultiModalPlan planMultiModalLazy(Roadmap& roadmap, const MmPrmContext& ctx,
                                  const MultiModalQuery& query, bool smooth = true,
                                  const RoadmapLandmarks* landmarks = nullptr,
                                  MultiModalSearch* search = nullptr);

}  // namespace morphnav::planning
