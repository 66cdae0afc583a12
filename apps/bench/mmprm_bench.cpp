// `morphnav bench mmprm`: MM-PRM roadmap construction against OMPL's PRM (Debian libompl-dev) on
// the air layer of cast_arena and warehouse at N = 1k, 5k, 20k; a multi-modal query at 5k nodes;
// and the MM-PRM's gap to the dense lattice oracle on the three worlds of issue #5.
//
// Fair comparison: both builders connect the very same N air states (our sampler's output, fed
// to OMPL in order through PRM::addMilestone), ask the same functions (AirMotionValidator's
// stateValid / motionValid behind OMPL's StateValidityChecker / MotionValidator), and use the
// same rule (every earlier node within R; OMPL through nn->nearestR on its own GNAT index).
// Both run on one thread and are timed in thread CPU time (`ratio`); sampling is excluded from
// both (reported separately for ours). Edge counts are reported for both, and the edge sets
// are compared pair by pair (`edge_sets_equal`). Our builder also uses certificates that need
// per-node data OMPL's pairwise interface cannot give (clearance balls and boxes at the
// ends), and the validator's SphereClearance, built once with the map for both and reported
// as `sphere_clearance_build_ms`. A second figure, `wall_ratio_2_threads`, is what a user
// gets by default: our builder on its two threads against OMPL's (single-threaded) milestone
// loop, in wall-clock time.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "bench/bench_result.hpp"
#include "mapping/scenario_maps.hpp"
#include "mapping/sphere_clearance.hpp"
#include "mmprm_oracle_cases.hpp"
#include "planning/multimodal_planner.hpp"

namespace morphnav::bench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

core::Vec3 toVec(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], v->values[2]};
}

class AirValidity : public ob::StateValidityChecker {
 public:
  AirValidity(const ob::SpaceInformationPtr& si, const planning::AirMotionValidator& air)
      : ob::StateValidityChecker(si), air_(&air) {}
  bool isValid(const ob::State* s) const override { return air_->stateValid(toVec(s)); }

 private:
  const planning::AirMotionValidator* air_;
};

class AirMotion : public ob::MotionValidator {
 public:
  AirMotion(const ob::SpaceInformationPtr& si, const planning::AirMotionValidator& air)
      : ob::MotionValidator(si), air_(&air) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = air_->motionValid(toVec(a), toVec(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  // PRM never asks for the last valid state; answer conservatively with the start.
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last) const override {
    if (checkMotion(a, b)) return true;
    if (last.first) si_->copyState(last.first, a);
    last.second = 0.0;
    return false;
  }

 private:
  const planning::AirMotionValidator* air_;
};

// PRM with its milestone insertion reachable, so that it connects our samples, in our order.
class ReplayPrm : public og::PRM {
 public:
  using og::PRM::addMilestone;
  using og::PRM::PRM;
};

struct OmplBuild {
  double ms = 0.0;
  double wall_ms = 0.0;
  std::size_t edges = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (i < j), sorted
};

// OMPL PRM over the air nodes of `r`, radius R; the minimum CPU time over `repeats` builds.
OmplBuild omplBuild(const planning::MmPrmContext& ctx, const planning::Roadmap& r,
                    const core::Aabb& box, int repeats) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int d = 0; d < 3; ++d) {
    bounds.setLow(d, box.min[d]);
    bounds.setHigh(d, box.max[d]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<AirValidity>(si, *ctx.air));
  si->setMotionValidator(std::make_shared<AirMotion>(si, *ctx.air));
  si->setup();
  OmplBuild out;
  out.ms = std::numeric_limits<double>::infinity();
  for (int rep = 0; rep < repeats; ++rep) {
    auto prm = std::make_shared<ReplayPrm>(si);
    prm->setProblemDefinition(std::make_shared<ob::ProblemDefinition>(si));
    // ConnectionStrategy returns a reference: the neighbour vector must outlive the call.
    auto nb = std::make_shared<std::vector<og::PRM::Vertex>>();
    ReplayPrm* raw = prm.get();
    const double radius = r.radius;
    prm->setConnectionStrategy(
        [raw, nb, radius](const og::PRM::Vertex v) -> const std::vector<og::PRM::Vertex>& {
          raw->getNearestNeighbors()->nearestR(v, radius, *nb);
          return *nb;
        });
    prm->setup();
    // States are allocated outside the timed region (our nodes exist before connecting, too).
    std::vector<ob::State*> states;
    for (const auto& n : r.nodes) {
      ob::State* s = si->allocState();
      auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      for (int d = 0; d < 3; ++d)
        v->values[d] = n.position[d];
      states.push_back(s);
    }
    double ms = 0.0;
    const double wall = wallMs(
        [&] {
          ms = timeMs(
              [&] {
                for (ob::State* s : states)
                  prm->addMilestone(s);
              },
              1);
        },
        1);
    out.ms = std::min(out.ms, ms);
    out.wall_ms = rep == 0 ? wall : std::min(out.wall_ms, wall);
    out.edges = prm->edgeCount();
    if (rep + 1 == repeats) {
      // Milestones were added in node order, so vertex v is node v.
      const og::PRM::Graph& g = prm->getRoadmap();
      out.pairs.clear();
      for (auto [e, end] = boost::edges(g); e != end; ++e) {
        const auto u = static_cast<std::uint32_t>(boost::source(*e, g));
        const auto v = static_cast<std::uint32_t>(boost::target(*e, g));
        out.pairs.emplace_back(std::min(u, v), std::max(u, v));
      }
      std::sort(out.pairs.begin(), out.pairs.end());
    }
  }
  return out;
}

// Our air edges as sorted (i < j) pairs.
std::vector<std::pair<std::uint32_t, std::uint32_t>> airPairs(const planning::Roadmap& r) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const auto& air = r.adjacency(true);
  for (std::uint32_t i = 0; i < r.size(); ++i) {
    for (const auto* e = air.begin(i); e != air.end(i); ++e) {
      if (e->to > i) out.emplace_back(i, e->to);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct World {
  world::Scenario scenario;
  mapping::ScenarioMaps maps;
  explicit World(const std::string& name)
      : scenario(world::loadBuiltinScenario(name)), maps(mapping::buildScenarioMaps(scenario)) {}
};

// The air sampler's box (sampleAir in mm_prm.cpp), as OMPL's state-space bounds.
core::Aabb airBox(const planning::MmPrmContext& ctx, const planning::MmPrmParams& p) {
  const double r = ctx.air->radius();
  core::Aabb b = ctx.bounds;
  b.min = {b.min.x() + r, b.min.y() + r,
           ctx.ground_height + std::max(p.min_air_height, planning::takeoffHeight(ctx))};
  b.max = {b.max.x() - r, b.max.y() - r,
           std::min({b.max.z() - r, ctx.ground_height + p.max_air_height,
                     ctx.ground_height + ctx.energy->profile().air.max_altitude})};
  return b;
}

BenchResult buildVsOmpl(const World& w, int n) {
  planning::MmPrmParams params;
  params.ground_nodes = 0;
  params.air_nodes = n;
  params.threads = 1;  // OMPL's PRM connects on the calling thread too
  const planning::MultiModalPlanner mm(w.scenario, w.maps, params);
  const auto& ctx = mm.context();
  // Best of several builds for both (the first ones also pay for cold caches, page faults and
  // the allocator settling: at 1k nodes the best of 15 was still ~10 % above the best of 50).
  const int repeats = n >= 20000 ? 1 : n > 1000 ? 20 : 100;
  planning::Roadmap full;
  const double with_sampling = timeMs([&] { full = planning::buildMmPrm(ctx, params); }, repeats);
  // Only connectNodes is timed: the node copy it starts from is made, and the previous result
  // freed, outside the timing (as OMPL's states are allocated and its planner destroyed
  // outside its timing).
  auto timedConnect = [&](int threads, bool wall, planning::Roadmap* keep) {
    double best = std::numeric_limits<double>::infinity();
    for (int rep = 0; rep < repeats; ++rep) {
      planning::Roadmap r;
      r.radius = full.radius;
      r.nodes = full.nodes;
      auto connect = [&] { planning::connectNodes(ctx, r, 0, threads); };
      best = std::min(best, wall ? wallMs(connect, 1) : timeMs(connect, 1));
      if (keep != nullptr && rep + 1 == repeats) *keep = std::move(r);
    }
    return best;
  };
  planning::Roadmap ours;
  const double ours_ms = timedConnect(1, false, &ours);
  // What a user gets by default: our two validation threads against OMPL's single-threaded
  // PRM::addMilestone loop, both in wall-clock time.
  const double ours_wall_2t = timedConnect(2, true, nullptr);
  const OmplBuild peer = omplBuild(ctx, full, airBox(ctx, params), repeats);
  // Built once with the validator (with the map), outside both timings: reported here.
  const double clearance_ms =
      timeMs([&] { const mapping::SphereClearance c(ctx.air->field(), ctx.air->radius()); }, 3);
  BenchResult b;
  b.name = "prm_build_" + w.scenario.name + "_N" + std::to_string(n);
  b.ours_ms = ours_ms;
  b.peer = "OMPL PRM::addMilestone (same samples, validity, motion check, radius)";
  b.peer_ms = peer.ms;
  const std::size_t ours_edges = ours.countEdges(false);
  b.extra = {{"nodes", ours.size()},
             {"radius_m", ours.radius},
             {"ours_edges", ours_edges},
             {"peer_edges", peer.edges},
             {"edge_difference", static_cast<long>(ours_edges) - static_cast<long>(peer.edges)},
             {"edge_sets_equal", airPairs(ours) == peer.pairs},
             {"sphere_clearance_build_ms", clearance_ms},
             {"ours_with_sampling_ms", with_sampling},
             {"ours_2_threads_wall_ms", ours_wall_2t},
             {"peer_wall_ms", peer.wall_ms},
             {"wall_ratio_2_threads", peer.wall_ms / ours_wall_2t}};
  return b;
}

BenchResult queryTime(const World& w, int from_goal, int to_goal, int n_total) {
  planning::MmPrmParams params;
  // The default ground : air proportion (2000 : 2500), scaled to n_total nodes.
  params.ground_nodes = n_total * 4 / 9;
  params.air_nodes = n_total - params.ground_nodes;
  planning::MultiModalPlanner mm(w.scenario, w.maps, params);
  mm.build();
  const double landmark_ms = timeMs(
      [&] { planning::RoadmapLandmarks::build(mm.roadmap(), mm.context(), params.landmarks); }, 3);
  planning::MultiModalQuery q;
  q.start = from_goal < 0 ? w.scenario.start.position
                          : w.scenario.goals.at(static_cast<std::size_t>(from_goal)).position;
  q.goal = w.scenario.goals.at(static_cast<std::size_t>(to_goal)).position;
  planning::MultiModalPlan plan;
  const double ms = timeMs([&] { plan = mm.plan(q); }, 20);
  planning::MultiModalPlan raw;
  const double search_ms = timeMs([&] { raw = mm.plan(q, false); }, 20);
  planning::MultiModalPlan plain;
  const double plain_ms = timeMs(
      [&] { plain = planning::planMultiModal(mm.roadmap(), mm.context(), q, true, nullptr); }, 20);
  // Every ordered pair of the scenario's start and goals: the slowest one.
  std::vector<core::Vec3> points{w.scenario.start.position};
  for (const auto& g : w.scenario.goals)
    points.push_back(g.position);
  double worst_ms = 0.0;
  std::string worst_pair;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (i == j) continue;
      planning::MultiModalQuery pq;
      pq.start = points[i];
      pq.goal = points[j];
      const double t = timeMs([&] { (void)mm.plan(pq); }, 5);
      if (t > worst_ms) {
        worst_ms = t;
        worst_pair = std::to_string(i) + "->" + std::to_string(j);
      }
    }
  }
  BenchResult b;
  b.name = "query_" + w.scenario.name + "_N" + std::to_string(n_total);
  b.ours_ms = ms;
  b.extra = {{"feasible", plan.feasible},
             {"energy_j", plan.energyTotal()},
             {"expansions", plan.expansions},
             {"without_smoothing_ms", search_ms},
             {"landmarks", params.landmarks},
             {"landmark_build_ms", landmark_ms},
             {"without_landmarks_ms", plain_ms},
             {"without_landmarks_expansions", plain.expansions},
             {"without_landmarks_energy_j", plain.energyTotal()},
             {"worst_pair_ms", worst_ms},
             {"worst_pair", worst_pair + " (0 = start, k = goal k)"},
             {"target_ms", 1.0}};
  return b;
}

// A fresh roadmap's first query: lazy build (costs only) + Lazy PRM's query loop, against the
// eager build + one search, on the same nodes, one thread each, no landmarks (a first query
// would not pay for them).
BenchResult lazyFirstQuery(const World& w, int from_goal, int to_goal, int n_total) {
  planning::MmPrmParams params;
  params.ground_nodes = n_total * 4 / 9;
  params.air_nodes = n_total - params.ground_nodes;
  params.threads = 1;
  params.landmarks = 0;
  const planning::MultiModalPlanner mm(w.scenario, w.maps, params);
  const auto& ctx = mm.context();
  planning::Roadmap sampled = planning::buildMmPrm(ctx, params);
  planning::MultiModalQuery q;
  q.start = from_goal < 0 ? w.scenario.start.position
                          : w.scenario.goals.at(static_cast<std::size_t>(from_goal)).position;
  q.goal = w.scenario.goals.at(static_cast<std::size_t>(to_goal)).position;
  auto firstQuery = [&](bool lazy, planning::Roadmap& keep, planning::MultiModalPlan& plan,
                        planning::MultiModalSearch& search) {
    double best = std::numeric_limits<double>::infinity();
    for (int rep = 0; rep < 5; ++rep) {
      planning::Roadmap r;
      r.radius = sampled.radius;
      r.nodes = sampled.nodes;
      best = std::min(best, timeMs(
                                [&] {
                                  planning::connectNodes(ctx, r, 0, 1, lazy);
                                  plan = planning::planMultiModalLazy(r, ctx, q, true, nullptr,
                                                                      &search);
                                },
                                1));
      if (rep == 4) keep = std::move(r);
    }
    return best;
  };
  planning::Roadmap lazy, eager;
  planning::MultiModalPlan lazy_plan, eager_plan;
  planning::MultiModalSearch lazy_search, eager_search;
  const double lazy_ms = firstQuery(true, lazy, lazy_plan, lazy_search);
  const double eager_ms = firstQuery(false, eager, eager_plan, eager_search);
  const std::size_t stored = lazy.countEdges(true) + lazy.countEdges(false);
  const std::size_t unchecked = lazy.countUnchecked(true) + lazy.countUnchecked(false);
  BenchResult b;
  b.name = "lazy_first_query_" + w.scenario.name + "_N" + std::to_string(n_total);
  b.ours_ms = lazy_ms;
  b.peer = "morphnav eager build + query (same nodes, same query, one thread)";
  b.peer_ms = eager_ms;
  b.extra = {{"feasible", lazy_plan.feasible && eager_plan.feasible},
             {"energy_j", lazy_plan.energyTotal()},
             {"eager_energy_j", eager_plan.energyTotal()},
             {"expansions", lazy_search.expansions},
             {"edges_validated", lazy_search.edges_validated},
             {"edges_invalid", lazy_search.edges_invalid},
             {"pairs_validated", stored - unchecked},
             {"pairs_stored", stored},
             {"eager_pairs", eager.countEdges(true) + eager.countEdges(false)}};
  return b;
}

BenchResult oracleGap(const testutil::OracleCase& c) {
  testutil::OracleCaseRunner runner(c);
  const double oracle_ms = timeMs([&] { runner.solveOracle(); }, 1);
  testutil::OracleGapRow row;
  const double mm_ms = timeMs([&] { row = runner.run(1.0); }, 1);
  BenchResult b;
  b.name = "oracle_gap_" + c.scenario + "_N" + std::to_string(row.ground_nodes + row.air_nodes);
  b.ours_ms = mm_ms;
  b.peer = "dense lattice oracle (A*, 0.1 m, 98-move air / 32-move ground stencil)";
  b.peer_ms = oracle_ms;
  b.extra = {{"query", c.query},
             {"ours_cost", row.mmprm_j},
             {"ours_graph_cost", row.mmprm_graph_j},
             {"peer_cost", runner.oracle().energy_j},
             {"gap_pct", row.gap_pct},
             {"graph_gap_pct", row.graph_gap_pct}};
  return b;
}

}  // namespace

std::vector<BenchResult> runMmprmBench() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::vector<BenchResult> out;
  const World cast("cast_arena"), warehouse("warehouse");
  for (const World* w : {&cast, &warehouse}) {
    for (int n : {1000, 5000, 20000})
      out.push_back(buildVsOmpl(*w, n));
  }
  out.push_back(queryTime(cast, 0, 1, 5000));
  out.push_back(queryTime(warehouse, -1, 0, 5000));
  out.push_back(lazyFirstQuery(cast, 0, 1, 5000));
  out.push_back(lazyFirstQuery(warehouse, -1, 0, 5000));
  for (const auto& c : testutil::oracleCases())
    out.push_back(oracleGap(c));
  return out;
}

}  // namespace morphnav::bench
