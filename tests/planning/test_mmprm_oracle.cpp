// MM-PRM versus the dense lattice oracle (issue #5, "convergence to the true optimum") on
// cast_arena, platform and gap_detour: the MM-PRM plan is within 5 % of the oracle's optimal
// energy at the default N, not implausibly below it, and the roadmap's own optimum approaches
// it as N grows. Prints the table.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "mmprm_oracle_cases.hpp"
#include "robot/energy_model.hpp"

namespace morphnav {
namespace {

using testutil::OracleCaseRunner;

// Node-count scales of the default MmPrmParams (1 = the default N).
constexpr double kScales[] = {0.25, 0.5, 1.0, 2.0};
constexpr double kDefaultGapBoundPct = 5.0;  // issue #5

// How far below the oracle a valid plan can be, %: the lattice path is longer than the
// continuous optimum by at most 2.7 % in the air (98-move stencil) and 1.3 % on the ground
// (32 moves; lattice_oracle.hpp), and it can take off and land only at lattice columns, up to
// one spacing of flight farther from where the continuous optimum does, per morph. A plan
// further below than this is flying through something.
double latticeSlackPct(const planning::LatticeOracleResult& o, const world::Scenario& sc,
                       double spacing) {
  const robot::EnergyModel e(sc.robot);
  const double per_m_air = e.flyingEdgeCost(core::Vec3::Zero(), core::Vec3::UnitX());
  const double slack_j = 0.027 * o.air_j + 0.013 * o.ground_j + o.transitions * spacing * per_m_air;
  return 100.0 * slack_j / o.energy_j;
}

class MmPrmOracle : public ::testing::TestWithParam<int> {};

TEST_P(MmPrmOracle, GapBoundedAtDefaultNAndShrinksWithN) {
  const auto c = testutil::oracleCases().at(static_cast<std::size_t>(GetParam()));
  auto runner = std::make_unique<OracleCaseRunner>(c);
  const auto& oracle = runner->oracle();
  ASSERT_TRUE(oracle.found) << c.scenario;
  std::printf(
      "\n%s, %s: oracle %.1f J (ground %.1f, air %.1f, transitions %.1f x%d), "
      "%zu lattice states, %zu expanded\n",
      c.scenario.c_str(), c.query.c_str(), oracle.energy_j, oracle.ground_j, oracle.air_j,
      oracle.transition_j, oracle.transitions, oracle.states, oracle.expansions);
  std::printf("%8s %8s %12s %12s %12s %8s %8s\n", "N_w", "N_f", "MM-PRM J", "graph J", "oracle J",
              "gap %", "graph %");
  std::vector<testutil::OracleGapRow> rows;
  for (double s : kScales) {
    const auto row = runner->run(s);
    ASSERT_TRUE(row.feasible) << c.scenario << " at scale " << s;
    std::printf("%8d %8d %12.1f %12.1f %12.1f %8.2f %8.2f\n", row.ground_nodes, row.air_nodes,
                row.mmprm_j, row.mmprm_graph_j, oracle.energy_j, row.gap_pct, row.graph_gap_pct);
    rows.push_back(row);
  }
  const auto& at_default = rows[2];
  // Issue #5: within 5 % at the default N. Measured (seed 1), after the take-off / landing
  // refinement and the rope flight profile (plan_refinement.hpp): cast_arena -1.9 %, platform
  // -2.5 %, gap_detour +0.2 %; before them 9.2 %, 2.5 % and 0.2 %. The negative gaps are the
  // oracle's own lattice error: at 0.05 m spacing it finds 4912.6 J (cast_arena) and 4397.0 J
  // (platform), and the plans are within -0.5 % of those.
  EXPECT_LT(at_default.gap_pct, kDefaultGapBoundPct) << c.scenario;
  EXPECT_GE(at_default.gap_pct, -latticeSlackPct(oracle, runner->scenario(), 0.1)) << c.scenario;
  EXPECT_LE(at_default.gap_pct, at_default.graph_gap_pct + 1e-9) << c.scenario;
  // Convergence: the graph optimum at the largest N is no worse than at the smallest. After
  // post-processing, every N from the smallest up is already at the continuous optimum of its
  // mode sequence to within about +-0.15 points (platform: -2.54, -2.51, -2.50, -2.40 %), so
  // the plan at the largest N only has to be no worse than that, with room for that scatter.
  EXPECT_LE(rows.back().graph_gap_pct, rows.front().graph_gap_pct) << c.scenario;
  EXPECT_LE(rows.back().gap_pct, rows.front().gap_pct + 0.5) << c.scenario;
}

INSTANTIATE_TEST_SUITE_P(
    Worlds, MmPrmOracle, ::testing::Values(0, 1, 2), [](const ::testing::TestParamInfo<int>& info) {
      return testutil::oracleCases().at(static_cast<std::size_t>(info.param)).scenario;
    });

TEST(LatticeOracle, DijkstraAndAStarAgree) {
  // The heuristic is consistent, so A* settles the same optimum as plain Dijkstra.
  const auto sc = world::loadBuiltinScenario("platform");
  const auto maps = mapping::buildScenarioMaps(sc);
  planning::MultiModalPlanner probe(sc, maps);
  planning::LatticeOracleParams p;
  p.spacing = 0.2;
  const auto a = planning::solveLatticeOracle(probe.context(), probe.params(), sc.start.position,
                                              sc.goals.at(1).position, p);
  p.use_heuristic = false;
  const auto d = planning::solveLatticeOracle(probe.context(), probe.params(), sc.start.position,
                                              sc.goals.at(1).position, p);
  ASSERT_TRUE(a.found);
  ASSERT_TRUE(d.found);
  EXPECT_NEAR(a.energy_j, d.energy_j, 1e-6 * d.energy_j);
  EXPECT_LE(a.expansions, d.expansions);
  EXPECT_GE(a.transitions, 1);  // the platform top is reachable by air only
}

TEST(LatticeOracle, StencilsArePrimitive) {
  EXPECT_EQ(planning::latticeStencil(1, 3).size(), 26u);
  EXPECT_EQ(planning::latticeStencil(2, 3).size(), 98u);
  EXPECT_EQ(planning::latticeStencil(2, 2).size(), 16u);
  EXPECT_EQ(planning::latticeStencil(3, 2).size(), 32u);
}

}  // namespace
}  // namespace morphnav
