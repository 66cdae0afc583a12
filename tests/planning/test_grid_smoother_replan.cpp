#include <gtest/gtest.h>

#include <cmath>

#include "planning/grid_astar.hpp"
#include "planning/grid_path_smoother.hpp"
#include "planning/replan_policy.hpp"
#include "support/random_costmaps.hpp"

using namespace morphnav;
using planning::GridAStar;
using planning::ReplanReason;

TEST(SegmentCost, ExactInFreeSpaceAndBlockedThroughObstacles) {
  mapping::Costmap2D map(50, 50, 0.1, {0.0, 0.0});
  GridAStar astar;
  EXPECT_NEAR(planning::segmentCost(astar, map, {0.05, 0.05}, {3.05, 4.05}), 5.0, 1e-12);
  // A uniform cost c multiplies the length by 1 + 3 c / 252.
  map.fill(84);
  EXPECT_NEAR(planning::segmentCost(astar, map, {0.05, 0.05}, {3.05, 4.05}), 5.0 * 2.0, 1e-12);
  map.fill(0);
  map.setCost(10, 10, 254);
  EXPECT_TRUE(std::isinf(planning::segmentCost(astar, map, {0.55, 0.55}, {2.05, 2.05})));
  // Diagonal exactly through the corner of (10,10): the blocked side cell counts.
  map.setCost(10, 10, 0);
  map.setCost(11, 10, 254);
  EXPECT_TRUE(std::isinf(
      planning::segmentCost(astar, map, {1.0 - 0.05, 1.0 - 0.05}, {1.2 - 0.05, 1.2 - 0.05})));
  EXPECT_TRUE(std::isinf(planning::segmentCost(astar, map, {0.05, 0.05}, {6.0, 0.05})));
}

TEST(Smoother, NeverEntersBlockedCellsAndNeverCostsMore) {
  GridAStar astar;
  int checked = 0;
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    const auto map = testutil::clutterCostmap(120, 90, 0.1, seed);
    const auto r = astar.planCells(map, {2, 2}, {115, 85});
    if (!r.ok()) continue;
    ++checked;
    const auto smooth = planning::smoothGridPath(astar, map, r, {});
    ASSERT_GE(smooth.size(), 2u);
    EXPECT_EQ(smooth.front(), r.points.front());
    EXPECT_EQ(smooth.back(), r.points.back());
    double cost = 0.0;
    for (std::size_t i = 1; i < smooth.size(); ++i) {
      const double c = planning::segmentCost(astar, map, smooth[i - 1], smooth[i]);
      ASSERT_TRUE(std::isfinite(c)) << "segment " << i << " enters a blocked cell";
      cost += c;
    }
    // The grid path's own cost is at least the smoothed one (cost-aware shortcuts only).
    EXPECT_LE(cost, r.cost + 1e-9);
    EXPECT_LT(smooth.size(), r.points.size());
  }
  EXPECT_GT(checked, 15);
}

TEST(Smoother, FreeSpaceBecomesStraightSegmentsAndResamples) {
  mapping::Costmap2D map(100, 60, 0.05, {0.0, 0.0});
  GridAStar astar;
  const auto r = astar.planCells(map, {0, 10}, {99, 40});
  planning::SmoothingParams p;
  p.max_shortcut_m = 100.0;
  EXPECT_EQ(planning::smoothGridPath(astar, map, r, p).size(), 2u);
  p.output_spacing_m = 0.1;
  const auto dense = planning::smoothGridPath(astar, map, r, p);
  for (std::size_t i = 1; i < dense.size(); ++i)
    EXPECT_LE((dense[i] - dense[i - 1]).norm(), 0.1 + 1e-12);
}

class ReplanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    map = mapping::Costmap2D(100, 40, 0.05, {0.0, 0.0});
    path = astar.planCells(map, {5, 20}, {95, 20});
    ASSERT_TRUE(path.ok());
    policy.setPath(map, path);
  }
  mapping::Costmap2D map;
  GridAStar astar;
  planning::GridPlanResult path;
  planning::ReplanPolicy policy;
};

TEST_F(ReplanTest, NothingChangedNoReplan) {
  EXPECT_EQ(policy.check(astar, map, map.mapToWorld(5, 20)), ReplanReason::kNone);
  EXPECT_EQ(policy.check(astar, map, map.mapToWorld(30, 21)), ReplanReason::kNone);
  EXPECT_EQ(policy.progressIndex(), 25u);
}

TEST_F(ReplanTest, BlockedAheadButNotBehind) {
  policy.check(astar, map, map.mapToWorld(40, 20));
  map.setCost(20, 20, 254);  // behind the robot: irrelevant
  EXPECT_EQ(policy.check(astar, map, map.mapToWorld(40, 20)), ReplanReason::kNone);
  map.setCost(60, 20, 254);
  EXPECT_EQ(policy.check(astar, map, map.mapToWorld(40, 20)), ReplanReason::kPathBlocked);
}

TEST_F(ReplanTest, CostChangeKeepsPathUnlessNewOneIsMeaningfullyCheaper) {
  for (int x = 50; x < 55; ++x)
    map.setCost(x, 20, 100);
  const auto reason = policy.check(astar, map, map.mapToWorld(10, 20));
  ASSERT_EQ(reason, ReplanReason::kMapChangedOnPath);
  const auto candidate = astar.plan(map, map.mapToWorld(10, 20), map.mapToWorld(95, 20));
  ASSERT_TRUE(candidate.ok());
  // A slight detour is only marginally cheaper than driving over the cost bump: keep the path.
  EXPECT_LT(candidate.cost, policy.remainingCost(astar, map));
  EXPECT_FALSE(policy.shouldAdopt(astar, map, candidate, reason));
  policy.acknowledgeMap(map);
  EXPECT_EQ(policy.check(astar, map, map.mapToWorld(10, 20)), ReplanReason::kNone);
}

TEST_F(ReplanTest, DeviationTriggersReplanAndAnyValidPlanIsAdopted) {
  const auto reason = policy.check(astar, map, map.mapToWorld(30, 35));  // 0.75 m off
  EXPECT_EQ(reason, ReplanReason::kDeviated);
  const auto candidate = astar.plan(map, map.mapToWorld(30, 35), map.mapToWorld(95, 20));
  EXPECT_TRUE(policy.shouldAdopt(astar, map, candidate, reason));
}
