#include "planning/multimodal_astar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace morphnav::planning {
namespace {

using robot::LocomotionMode;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool acceptsGoal(GoalMode m, bool air) {
  return m == GoalMode::kAny || (m == GoalMode::kAir) == air;
}

}  // namespace

QueryGraph::QueryGraph(const Roadmap& roadmap, const MmPrmContext& ctx,
                       const MultiModalQuery& query, const RoadmapLandmarks* landmarks)
    : roadmap_(&roadmap),
      ctx_(&ctx),
      morph_to_uas_(ctx.energy->transitionCost(LocomotionMode::kGround, LocomotionMode::kAir)),
      morph_to_ugv_(ctx.energy->transitionCost(LocomotionMode::kAir, LocomotionMode::kGround)) {
  const core::Vec3 pts[2] = {query.start, query.goal};
  const char* names[2] = {"start", "goal"};
  for (int k = 0; k < 2; ++k) {
    extra_[k] = classifyPoint(ctx, pts[k]);
    if (extra_[k].kind == NodeKind::kAir && !ctx.air->stateValid(pts[k])) {
      throw std::invalid_argument(std::string(names[k]) +
                                  " is neither on a drivable surface nor in free air space");
    }
  }
  if (extra_[0].kind == NodeKind::kAir && query.start_mode == LocomotionMode::kGround) {
    throw std::invalid_argument("start is not on a drivable surface but the start mode is ground");
  }
  if (extra_[1].kind == NodeKind::kAir && query.goal_mode == GoalMode::kGround) {
    throw std::invalid_argument("goal is not on a drivable surface but ground mode is required");
  }
  const double r2 = roadmap.radius * roadmap.radius;
  auto edgesBetween = [&](const RoadmapNode& a, const RoadmapNode& b, std::uint32_t to,
                          std::vector<RoadmapEdge>& out) {
    const float g = driveCost(ctx, a, b), f = flightCost(ctx, a, b);
    if (std::isfinite(g) || std::isfinite(f)) out.push_back({to, g, f});
  };
  // Brute-force radius scan: O(N) per query is cheaper than building an index per query.
  std::vector<std::pair<std::uint32_t, RoadmapEdge>> into;
  for (std::uint32_t i = 0; i < roadmap.size(); ++i) {
    const RoadmapNode& n = roadmap.nodes[i];
    if ((n.position - extra_[0].position).squaredNorm() <= r2) {
      edgesBetween(extra_[0], n, i, extra_edges_[0]);
    }
    if ((n.position - extra_[1].position).squaredNorm() <= r2) {
      std::vector<RoadmapEdge> tmp;
      edgesBetween(n, extra_[1], goalNode(), tmp);
      for (const auto& e : tmp)
        into.emplace_back(i, e);
    }
  }
  if ((extra_[0].position - extra_[1].position).squaredNorm() <= r2) {
    edgesBetween(extra_[0], extra_[1], goalNode(), extra_edges_[0]);
  }
  into_offsets_.assign(roadmap.size() + 1, 0);
  for (const auto& [from, e] : into)
    ++into_offsets_[from + 1];
  for (std::size_t i = 0; i < roadmap.size(); ++i)
    into_offsets_[i + 1] += into_offsets_[i];
  into_extra_ = std::move(into);  // already sorted by `from` (scan order)
  if (landmarks != nullptr && !landmarks->empty()) {
    if (landmarks->stateCount() != roadmap.size() * 2) {
      throw std::invalid_argument("QueryGraph: landmarks were built for another roadmap");
    }
    landmarks_ = landmarks;
    // Exact cost from each landmark to the goal: through the goal's in-edges (paths from a
    // landmark never pass the start, which has no in-edges), then a morph at the goal.
    goal_cost_.assign(static_cast<std::size_t>(landmarks->count()), kInf);
    for (int k = 0; k < landmarks->count(); ++k) {
      double d[2] = {kInf, kInf};
      for (const auto& [from, e] : into_extra_) {
        if (std::isfinite(e.ground_cost)) {
          d[0] = std::min(d[0], landmarks->cost(k, from * 2) + e.ground_cost);
        }
        if (std::isfinite(e.air_cost)) {
          d[1] = std::min(d[1], landmarks->cost(k, from * 2 + 1) + e.air_cost);
        }
      }
      if (extra_[1].kind == NodeKind::kGround && extra_[1].landing) {
        const double ground = std::min(d[0], d[1] + morph_to_ugv_);
        d[1] = std::min(d[1], d[0] + morph_to_uas_);
        d[0] = ground;
      }
      double best = kInf;
      for (bool air : {false, true}) {
        if (acceptsGoal(query.goal_mode, air)) best = std::min(best, d[air ? 1 : 0]);
      }
      goal_cost_[static_cast<std::size_t>(k)] = best;
    }
  }
}

double multiModalHeuristic(const QueryGraph& graph, const MultiModalQuery& query,
                           std::uint32_t node, bool air) {
  const auto& energy = *graph.context().energy;
  double h = energy.heuristic(graph.node(node).position, graph.node(graph.goalNode()).position);
  // A required final mode costs one morph from the other mode.
  if (query.goal_mode == GoalMode::kGround && air) {
    h += energy.transitionCost(LocomotionMode::kAir, LocomotionMode::kGround);
  } else if (query.goal_mode == GoalMode::kAir && !air) {
    h += energy.transitionCost(LocomotionMode::kGround, LocomotionMode::kAir);
  }
  return std::max(h, graph.landmarkBound(node, air));
}

MultiModalSearch searchMultiModal(const QueryGraph& graph, const MultiModalQuery& query,
                                  bool use_heuristic) {
  const std::size_t n_states = graph.nodeCount() * 2;
  std::vector<double> g(n_states, kInf);
  std::vector<std::uint32_t> parent(n_states, std::numeric_limits<std::uint32_t>::max());
  std::vector<char> closed(n_states, 0);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  // Each state's heuristic once (with landmarks it reads a table row).
  std::vector<double> h_memo(use_heuristic ? n_states : 0, -1.0);
  auto h = [&](std::uint32_t state) {
    if (!use_heuristic) return 0.0;
    double& m = h_memo[state];
    if (m < 0.0) m = multiModalHeuristic(graph, query, state / 2, state % 2);
    return m;
  };
  const std::uint32_t start =
      graph.startNode() * 2 + (query.start_mode == LocomotionMode::kAir ? 1 : 0);
  g[start] = 0.0;
  open.push({h(start), start});
  MultiModalSearch out;
  std::uint32_t goal_state = 0;
  while (!open.empty()) {
    const std::uint32_t s = open.top().second;  // not a structured binding: captured below
    open.pop();
    if (closed[s]) continue;
    closed[s] = 1;
    ++out.expansions;
    const std::uint32_t node = s / 2;
    const bool air = s % 2;
    if (node == graph.goalNode() && acceptsGoal(query.goal_mode, air)) {
      out.found = true;
      goal_state = s;
      break;
    }
    graph.forEachEdge(node, air, [&](std::uint32_t to, bool to_air, double cost) {
      const std::uint32_t t = to * 2 + (to_air ? 1 : 0);
      if (closed[t]) return;
      const double ng = g[s] + cost;
      if (ng < g[t]) {
        g[t] = ng;
        parent[t] = s;
        open.push({ng + h(t), t});
      }
    });
  }
  if (!out.found) return out;
  out.cost = g[goal_state];
  for (std::uint32_t s = goal_state; s != std::numeric_limits<std::uint32_t>::max();
       s = parent[s]) {
    out.states.emplace_back(s / 2, s % 2 != 0);
  }
  std::reverse(out.states.begin(), out.states.end());
  return out;
}

MultiModalSearch searchMultiModalLazy(const QueryGraph& graph, const MultiModalQuery& query,
                                      Roadmap& roadmap) {
  if (&graph.roadmap() != &roadmap) {
    throw std::invalid_argument("searchMultiModalLazy: the query graph is over another roadmap");
  }
  const MmPrmContext& ctx = graph.context();
  const std::size_t n_states = graph.nodeCount() * 2;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  constexpr std::size_t kChecked = QueryGraph::kNotRoadmapEdge;
  std::vector<double> g(n_states, kInf);     // closed states: the optimal cost
  std::vector<double> best(n_states, kInf);  // open states: the best arrival offered
  std::vector<std::uint32_t> parent(n_states, kNone);
  std::vector<char> closed(n_states, 0);
  std::vector<double> h_memo(n_states, -1.0);
  auto h = [&](std::uint32_t state) {
    double& m = h_memo[state];
    if (m < 0.0) m = multiModalHeuristic(graph, query, state / 2, state % 2);
    return m;
  };
  struct Arrival {
    double f, g;
    std::uint32_t to, from;
    std::size_t edge;  // the roadmap edge from -> to, or kChecked
    bool operator>(const Arrival& o) const { return f > o.f; }
  };
  std::priority_queue<Arrival, std::vector<Arrival>, std::greater<>> open;
  auto offer = [&](std::uint32_t from, std::uint32_t to, double ng, std::size_t edge) {
    if (closed[to] || !(ng < best[to])) return;
    best[to] = ng;
    open.push({ng + h(to), ng, to, from, edge});
  };
  // A dead arrival may have kept better ones than the rest of the open list from being
  // offered: offer the best arrival from a closed predecessor again. The predecessors of a
  // roadmap state are its row's nodes (pairs), its other mode (a morph) and the start.
  auto reoffer = [&](std::uint32_t t) {
    const std::uint32_t node = t / 2;
    const bool air = t % 2 != 0;
    best[t] = kInf;
    double bg = kInf;
    std::uint32_t bfrom = kNone;
    std::size_t bedge = kChecked;
    auto from = [&](std::uint32_t p) {
      if (!closed[p]) return;
      graph.forEachEdgeIndexed(p / 2, p % 2 != 0,
                               [&](std::uint32_t to, bool to_air, double c, std::size_t e) {
                                 if (to * 2 + (to_air ? 1u : 0u) != t || !(g[p] + c < bg)) return;
                                 bg = g[p] + c;
                                 bfrom = p;
                                 bedge = e;
                               });
    };
    const Roadmap::ModeAdjacency& adj = roadmap.adjacency(air);
    for (const Roadmap::ModeEdge* e = adj.begin(node); e != adj.end(node); ++e)
      from(e->to * 2 + (air ? 1u : 0u));
    from(node * 2 + (air ? 0u : 1u));
    from(graph.startNode() * 2 + (air ? 1u : 0u));
    if (bfrom != kNone) offer(bfrom, t, bg, bedge);
  };
  const std::uint32_t start =
      graph.startNode() * 2 + (query.start_mode == LocomotionMode::kAir ? 1 : 0);
  offer(kNone, start, 0.0, kChecked);
  MultiModalSearch out;
  std::uint32_t goal_state = kNone;
  while (!open.empty()) {
    const Arrival a = open.top();
    open.pop();
    if (closed[a.to] || a.g > best[a.to]) continue;  // closed, or offered better since
    if (a.edge != kChecked) {
      const bool air = a.to % 2 != 0;
      const std::uint32_t u = a.from / 2, v = a.to / 2;
      if (roadmap.adjacency(air).isUnchecked(a.edge)) {
        const RoadmapNode &nu = roadmap.nodes[u], &nv = roadmap.nodes[v];
        const bool valid = std::isfinite(air ? flightCost(ctx, nu, nv) : driveCost(ctx, nu, nv));
        roadmap.setChecked(air, u, v, valid);
        ++out.edges_validated;
        out.edges_invalid += valid ? 0 : 1;
      }
      if (roadmap.adjacency(air).edges[a.edge].cost == kNoEdge) {
        reoffer(a.to);
        continue;
      }
    }
    closed[a.to] = 1;
    g[a.to] = a.g;
    parent[a.to] = a.from;
    ++out.expansions;
    const std::uint32_t node = a.to / 2;
    const bool air = a.to % 2 != 0;
    if (node == graph.goalNode() && acceptsGoal(query.goal_mode, air)) {
      goal_state = a.to;
      break;
    }
    graph.forEachEdgeIndexed(node, air,
                             [&](std::uint32_t to, bool to_air, double c, std::size_t e) {
                               offer(a.to, to * 2 + (to_air ? 1u : 0u), a.g + c, e);
                             });
  }
  if (goal_state == kNone) return out;
  out.found = true;
  out.cost = g[goal_state];
  for (std::uint32_t s = goal_state; s != kNone; s = parent[s])
    out.states.emplace_back(s / 2, s % 2 != 0);
  std::reverse(out.states.begin(), out.states.end());
  return out;
}

}  // namespace morphnav::planning
