#pragma once
// The MM-PRM versus dense-lattice-oracle comparison, shared by tests/planning/
// test_mmprm_oracle.cpp and `morphnav bench mmprm` (so the test and the bench report one table).

#include <string>
#include <vector>

#include "mapping/scenario_maps.hpp"
#include "planning/lattice_oracle.hpp"
#include "planning/multimodal_planner.hpp"
#include "world/scenario.hpp"

namespace morphnav::testutil {

struct OracleCase {
  std::string scenario;
  std::string query;  ///< words for the table
  int from_goal;      ///< index into the scenario's goals, -1 = the start
  int to_goal;
};

/// The three worlds of issue #5: over the wall, onto the platform, detour versus hop.
inline std::vector<OracleCase> oracleCases() {
  return {{"cast_arena", "wp1 -> wp2", 0, 1},
          {"platform", "start -> wp2 (platform top)", -1, 1},
          {"gap_detour", "start -> goal", -1, 0}};
}

struct OracleGapRow {
  int ground_nodes = 0, air_nodes = 0;
  bool feasible = false;
  double mmprm_j = 0.0;        ///< plan energy after smoothing (what `morphnav plan` reports)
  double mmprm_graph_j = 0.0;  ///< search cost on the roadmap graph, before smoothing
  double gap_pct = 0.0;        ///< (mmprm_j - oracle) / oracle, %
  double graph_gap_pct = 0.0;
};

/// One world: its maps, the query and the oracle's answer, then MM-PRM rows at several N.
class OracleCaseRunner {
 public:
  explicit OracleCaseRunner(const OracleCase& c)
      : case_(c),
        scenario_(world::loadBuiltinScenario(c.scenario)),
        maps_(mapping::buildScenarioMaps(scenario_)) {
    from_ = c.from_goal < 0 ? scenario_.start.position
                            : scenario_.goals.at(static_cast<std::size_t>(c.from_goal)).position;
    to_ = scenario_.goals.at(static_cast<std::size_t>(c.to_goal)).position;
  }

  /// Runs the oracle (once; oracle() runs it on first use).
  void solveOracle() {
    // The oracle uses the planner's validators and energy model through its context.
    const planning::MultiModalPlanner probe(scenario_, maps_);
    oracle_ = planning::solveLatticeOracle(probe.context(), probe.params(), from_, to_);
    solved_ = true;
  }
  const planning::LatticeOracleResult& oracle() {
    if (!solved_) solveOracle();
    return oracle_;
  }
  const OracleCase& oracleCase() const { return case_; }
  const world::Scenario& scenario() const { return scenario_; }

  /// MM-PRM with the default parameters, node counts scaled by `scale`.
  OracleGapRow run(double scale, std::uint64_t seed = 1) {
    planning::MmPrmParams params;
    params.ground_nodes = static_cast<int>(params.ground_nodes * scale + 0.5);
    params.air_nodes = static_cast<int>(params.air_nodes * scale + 0.5);
    params.seed = seed;
    planning::MultiModalPlanner mm(scenario_, maps_, params);
    mm.build();
    planning::MultiModalQuery q;
    q.start = from_;
    q.goal = to_;
    OracleGapRow row;
    row.ground_nodes = params.ground_nodes;
    row.air_nodes = params.air_nodes;
    const auto plan = mm.plan(q, true);
    row.feasible = plan.feasible;
    if (!plan.feasible || !oracle().found) return row;
    row.mmprm_j = plan.energyTotal();
    row.mmprm_graph_j = mm.plan(q, false).energyTotal();
    row.gap_pct = 100.0 * (row.mmprm_j - oracle_.energy_j) / oracle_.energy_j;
    row.graph_gap_pct = 100.0 * (row.mmprm_graph_j - oracle_.energy_j) / oracle_.energy_j;
    return row;
  }

 private:
  OracleCase case_;
  world::Scenario scenario_;
  mapping::ScenarioMaps maps_;
  core::Vec3 from_ = core::Vec3::Zero(), to_ = core::Vec3::Zero();
  planning::LatticeOracleResult oracle_;
  bool solved_ = false;
};

}  // namespace morphnav::testutil
