// Grid A* optimality against an independent Dijkstra and boost::astar_search on the same graph.

#include <gtest/gtest.h>

#include <random>

#include "planning/grid_astar.hpp"
#include "planning/grid_reference.hpp"
#include "support/random_costmaps.hpp"

using namespace morphnav;
using planning::GridAStar;
using planning::GridCell;
using planning::GridPlanStatus;

namespace {

GridCell randomFreeCell(const mapping::Costmap2D& map, std::mt19937& rng) {
  std::uniform_int_distribution<int> ux(0, map.sizeX() - 1), uy(0, map.sizeY() - 1);
  for (;;) {
    const GridCell c{ux(rng), uy(rng)};
    if (map.cost(c.x, c.y) < 253) return c;
  }
}

void checkAgainstReferences(const mapping::Costmap2D& map, std::uint32_t seed, int queries,
                            int& solved, int& unsolved) {
  GridAStar astar;
  const auto graph = testutil::buildGridGraph(map, astar.params().cost_weight);
  const auto bg = testutil::toBoost(graph);
  std::vector<double> dist;
  std::vector<std::size_t> pred;
  std::mt19937 rng(seed);
  for (int q = 0; q < queries; ++q) {
    const GridCell s = randomFreeCell(map, rng), t = randomFreeCell(map, rng);
    const int si = s.y * map.sizeX() + s.x, ti = t.y * map.sizeX() + t.x;
    const double ref = testutil::dijkstra(graph, si, ti);
    const double boost_cost =
        testutil::boostAstar(bg, map.sizeX(), map.resolution(), si, ti, dist, pred);
    const auto r = astar.planCells(map, s, t);
    if (!std::isfinite(ref)) {
      EXPECT_EQ(r.status, GridPlanStatus::kNoPath) << "seed " << seed;
      EXPECT_FALSE(std::isfinite(boost_cost));
      ++unsolved;
      continue;
    }
    ++solved;
    ASSERT_TRUE(r.ok()) << "seed " << seed << " status " << gridPlanStatusName(r.status);
    EXPECT_NEAR(r.cost, ref, 1e-9 * std::max(1.0, ref)) << "seed " << seed;
    EXPECT_NEAR(boost_cost, ref, 1e-9 * std::max(1.0, ref)) << "seed " << seed;
    // The returned cells really are a path of that cost.
    EXPECT_EQ(r.cells.front(), s);
    EXPECT_EQ(r.cells.back(), t);
    EXPECT_NEAR(planning::gridPathCost(astar, map, r.cells), r.cost, 1e-9 * std::max(1.0, ref));
  }
}

}  // namespace

TEST(GridAStar, OptimalOnRandomClutter) {
  int solved = 0, unsolved = 0;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    const auto map =
        testutil::clutterCostmap(70 + seed % 30, 60 + seed % 40, 0.08 + 0.004 * (seed % 40), seed);
    checkAgainstReferences(map, seed, 3, solved, unsolved);
  }
  EXPECT_GT(solved, 100);
  EXPECT_GT(unsolved, 0) << "some queries should be disconnected by clutter";
}

TEST(GridAStar, OptimalOnRandomMazes) {
  int solved = 0, unsolved = 0;
  for (std::uint32_t seed = 100; seed < 150; ++seed) {
    const auto map = testutil::mazeCostmap(8 + seed % 6, 7 + seed % 5, 1 + seed % 3, seed);
    checkAgainstReferences(map, seed, 3, solved, unsolved);
  }
  EXPECT_GT(solved, 100);
}

TEST(GridAStar, ReportsEachFailureKind) {
  using planning::GridAStarParams;
  mapping::Costmap2D map(40, 40, 0.1, {-2.0, -2.0});
  // A closed ring of lethal cells around (0, 0).
  for (int i = 15; i <= 25; ++i) {
    map.setCost(i, 15, 254), map.setCost(i, 25, 254), map.setCost(15, i, 254),
        map.setCost(25, i, 254);
  }
  GridAStar astar;
  EXPECT_EQ(astar.plan(map, {-1.8, -1.8}, {0.05, 0.05}).status, GridPlanStatus::kNoPath);
  EXPECT_EQ(astar.plan(map, {-1.8, -1.8}, {5.0, 0.0}).status, GridPlanStatus::kGoalOffMap);
  EXPECT_EQ(astar.plan(map, {-9.0, 0.0}, {0.0, 0.0}).status, GridPlanStatus::kStartOffMap);
  EXPECT_EQ(astar.plan(map, {-0.45, -0.45}, {1.5, 1.5}).status, GridPlanStatus::kStartInCollision);
  EXPECT_EQ(astar.plan(map, {1.5, 1.5}, {-0.45, -0.45}).status, GridPlanStatus::kGoalInCollision);
  map.setCost(30, 30, mapping::kNoInformation);
  EXPECT_EQ(astar.planCells(map, {2, 2}, {30, 30}).status, GridPlanStatus::kGoalInCollision);
  // no_path exhausts exactly the reachable region: outside the ring, minus the unknown cell.
  const auto r = astar.plan(map, {-1.8, -1.8}, {0.05, 0.05});
  EXPECT_EQ(r.expansions, 40u * 40u - 11u * 11u - 1u);
  GridAStarParams limited;
  limited.max_expansions = 50;
  GridAStar bounded(limited);
  EXPECT_EQ(bounded.plan(map, {-1.8, -1.8}, {1.8, 1.8}).status, GridPlanStatus::kTimeout);
}

TEST(GridAStar, StraightLineInFreeSpaceAndBufferReuse) {
  mapping::Costmap2D map(100, 50, 0.05, {0.0, 0.0});
  GridAStar astar;
  const auto r = astar.planCells(map, {0, 10}, {99, 10});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.cost, 99 * 0.05, 1e-12);
  EXPECT_EQ(r.cells.size(), 100u);
  // Diagonal: 40 diagonal steps.
  const auto d = astar.planCells(map, {0, 0}, {40, 40});
  EXPECT_NEAR(d.cost, 40 * std::sqrt(2.0) * 0.05, 1e-12);
  // A second query on the same map gives the same answer (stale buffers would corrupt it).
  EXPECT_NEAR(astar.planCells(map, {0, 10}, {99, 10}).cost, r.cost, 1e-15);
}
