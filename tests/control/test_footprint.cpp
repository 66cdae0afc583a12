#include <gtest/gtest.h>

#include <random>

#include "control/footprint_checker.hpp"
#include "support/random_costmaps.hpp"

using namespace morphnav;

namespace {
const robot::BoxSize kUgv{0.70, 0.35, 0.35};
constexpr double kInflation = 0.55, kDecay = 5.0;
}  // namespace

TEST(Footprint, InflationCostFunction) {
  EXPECT_EQ(control::inflationCostAt(0.0, 0.175, kInflation, kDecay), 254);
  EXPECT_EQ(control::inflationCostAt(0.1, 0.175, kInflation, kDecay), 253);
  EXPECT_EQ(control::inflationCostAt(0.275, 0.175, kInflation, kDecay),
            static_cast<int>(252.0 * std::exp(-kDecay * 0.1)));
  EXPECT_EQ(control::inflationCostAt(0.6, 0.175, kInflation, kDecay), 0);
}

TEST(Footprint, FastPathAgreesWithFullCheckOnRandomPoses) {
  const double r_i = kUgv.inscribedRadius();
  // Obstacles only (no inflation) for the exact reference; inflated copy for the fast path.
  auto obstacles = testutil::clutterCostmap(160, 160, 0.04, 9, 0.05);
  for (std::size_t i = 0; i < obstacles.cellCount(); ++i) {
    if (obstacles.data()[i] != mapping::kLethalObstacle) obstacles.data()[i] = 0;
  }
  auto inflated = obstacles;
  testutil::inflateBruteForce(inflated, r_i, kInflation, kDecay);
  const control::FootprintChecker fast(kUgv, 0.05,
                                       control::InflationShape{r_i, kInflation, kDecay});
  const control::FootprintChecker exact(kUgv, 0.05, std::nullopt);
  EXPECT_GT(fast.safeCostBelow(), 0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.5, 7.5), yaw(-3.14, 3.14);
  int collisions = 0, fast_collisions = 0;
  for (int i = 0; i < 20000; ++i) {
    const core::Pose2 p{u(rng), u(rng), yaw(rng)};
    const bool truth = exact.check(obstacles, p).collision;
    const bool f = fast.check(inflated, p).collision;
    collisions += truth;
    fast_collisions += f;
    // Never miss a real collision; may be conservative (inscribed cells count as collision).
    if (truth) {
      EXPECT_TRUE(f) << p.x << "," << p.y << "," << p.yaw;
    }
  }
  EXPECT_GT(collisions, 500);
  EXPECT_LT(fast_collisions, collisions * 2);
}

TEST(Footprint, HeadingMatters) {
  // A wall 0.3 m beside the robot centre: clear when driving along it, a hit when turned 90 deg.
  mapping::Costmap2D map(80, 80, 0.05, {0.0, 0.0});
  for (int x = 0; x < 80; ++x)
    map.setCost(x, 46, mapping::kLethalObstacle);
  const control::FootprintChecker exact(kUgv, 0.05, std::nullopt);
  EXPECT_FALSE(exact.check(map, {2.0, 2.0, 0.0}).collision);
  EXPECT_TRUE(exact.check(map, {2.0, 2.0, 1.5708}).collision);
}
