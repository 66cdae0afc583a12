// Costmap from the 3D map against known answers: exact lethal cells of a box, inflation values
// against costmap_2d's formula with brute-force distances, platforms, incremental updates.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mapping/costmap_builder.hpp"
#include "mapping/occupancy_map.hpp"

namespace morphnav::mapping {
namespace {

using core::Vec3;
const core::Aabb kArea{{0, 0, 0}, {4, 4, 3}};

// costmap_2d's computeCost, written out independently of the implementation.
int expectedCost(double d, double r_in, double r_inf, double k) {
  if (d == 0.0) return 254;
  if (d <= r_in) return 253;
  if (d > r_inf) return 0;
  return static_cast<int>(252.0 * std::exp(-k * (d - r_in)));
}

TEST(OccupancyMapFill, BoxYieldsExactlyItsVoxels) {
  // 0.5 x 0.5 x 0.5 m box on x, y in [1, 1.5], z in [0, 0.5]: 10 x 10 x 10 voxels.
  const world::World w(kArea, 0.0, {world::Solid::box({1.25, 1.25, 0.25}, {0.5, 0.5, 0.5})});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, false);
  EXPECT_EQ(map.stats().occupied_voxels, 1000u);
  EXPECT_EQ(map.occupiedAt({1.01, 1.01, 0.01}), true);
  EXPECT_EQ(map.occupiedAt({0.99, 1.01, 0.01}), false);  // unknown counts as free
  OccupancyMap with_ground(0.05);
  with_ground.fillFromWorld(w, true);
  EXPECT_EQ(with_ground.stats().occupied_voxels, 1000u + 80u * 80u);
}

TEST(OccupancyMapFill, RotatedBoxAndCylinderCountVoxelCentres) {
  const world::Solid cyl = world::Solid::cylinder({2.0, 2.0}, 0.3, 0.0, 0.5);
  const world::World w(kArea, 0.0, {cyl});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, false);
  std::size_t expect = 0;
  for (int i = 0; i < 80; ++i) {
    for (int j = 0; j < 80; ++j) {
      const double x = (i + 0.5) * 0.05 - 2.0, y = (j + 0.5) * 0.05 - 2.0;
      if (x * x + y * y <= 0.09) expect += 10;
    }
  }
  EXPECT_EQ(map.stats().occupied_voxels, expect);
}

TEST(Costmap, BoxLethalCellsAndInflationMatchTheFormula) {
  const world::World w(kArea, 0.0, {world::Solid::box({1.25, 1.25, 0.25}, {0.5, 0.5, 0.5})});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  CostmapParams p;  // inscribed 0.175, inflation 0.55, k = 3
  CostmapBuilder b(kArea, 0.0, p);
  b.build(map);
  const Costmap2D& cm = b.costmap();
  ASSERT_EQ(cm.sizeX(), 80);
  EXPECT_EQ(b.lethalCells(), 100u);
  std::vector<core::Vec2> lethal;
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 80; ++i) {
      if (cm.cost(i, j) == kLethalObstacle) lethal.push_back(cm.mapToWorld(i, j));
    }
  }
  ASSERT_EQ(lethal.size(), 100u);
  int inscribed = 0, mismatches = 0;
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 80; ++i) {
      double d = 1e9;
      for (const auto& c : lethal)
        d = std::min(d, (cm.mapToWorld(i, j) - c).norm());
      if (d < 1e-9) d = 0.0;
      const int want = expectedCost(d, 0.175, 0.55, 3.0);
      if (want == 253) ++inscribed;
      if (cm.cost(i, j) != want) ++mismatches;
      EXPECT_NEAR(cm.elevation(i, j), 0.0, 1e-6);
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(inscribed, 0);
  // A spot value: 5 cells (0.25 m) east of the box's last lethal column.
  int mx, my;
  ASSERT_TRUE(cm.worldToMap(1.475 + 0.25, 1.275, mx, my));
  EXPECT_EQ(cm.cost(mx, my), 201);  // floor(252 exp(-3 * 0.075))
}

TEST(Costmap, HeightBandIgnoresOverheadAndFlatObjects) {
  // An overhead beam at 2.0 m and a 3 cm floor mat are not obstacles for the UGV.
  const world::World w(kArea, 0.0,
                       {world::Solid::box({2, 2, 2.1}, {3.0, 0.4, 0.2}),
                        world::Solid::box({1, 3, 0.015}, {0.5, 0.5, 0.03})});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  CostmapBuilder b(kArea, 0.0, CostmapParams{});
  b.build(map);
  EXPECT_EQ(b.lethalCells(), 0u);
  int mx, my;
  ASSERT_TRUE(b.costmap().worldToMap(1.0, 3.0, mx, my));
  EXPECT_NEAR(b.costmap().elevation(mx, my), 0.05, 1e-6);  // the mat's voxel top
}

TEST(Costmap, PlatformTopIsASeparateSurfaceWithLethalEdges) {
  // 2 x 2 x 1.2 platform on x, y in [1, 3].
  const world::World w(kArea, 0.0, {world::Solid::box({2, 2, 0.6}, {2, 2, 1.2}, 0.0, true)});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  CostmapBuilder b(kArea, 0.0, CostmapParams{});
  b.build(map);
  const Costmap2D& cm = b.costmap();
  int mx, my;
  ASSERT_TRUE(cm.worldToMap(2.0, 2.0, mx, my));
  EXPECT_NEAR(cm.elevation(mx, my), 1.2, 1e-6);
  EXPECT_EQ(cm.cost(mx, my), kFreeSpace);
  EXPECT_EQ(b.lethalCells(), 40u * 40u - 38u * 38u);  // the side ring
  ASSERT_TRUE(cm.worldToMap(1.025, 2.0, mx, my));
  EXPECT_EQ(cm.cost(mx, my), kLethalObstacle);
  ASSERT_TRUE(cm.worldToMap(0.5, 2.0, mx, my));
  EXPECT_NEAR(cm.elevation(mx, my), 0.0, 1e-6);
}

TEST(Costmap, SensorMapIsUnknownWhereNothingWasSeen) {
  OccupancyMap map(0.05);
  PointCloud ground;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j)
      ground.emplace_back(0.5f + i * 0.05f, 0.5f + j * 0.05f, -0.02f);
  }
  map.insertPointCloud(ground, {1.0, 1.0, 1.0});
  CostmapBuilder b(kArea, 0.0, CostmapParams{});
  b.build(map);
  int mx, my;
  ASSERT_TRUE(b.costmap().worldToMap(0.76, 0.76, mx, my));
  EXPECT_EQ(b.costmap().cost(mx, my), kFreeSpace);
  EXPECT_NEAR(b.costmap().elevation(mx, my), 0.0, 1e-6);
  ASSERT_TRUE(b.costmap().worldToMap(3.0, 3.0, mx, my));
  EXPECT_EQ(b.costmap().cost(mx, my), kNoInformation);
  EXPECT_TRUE(std::isnan(b.costmap().elevation(mx, my)));
}

TEST(Costmap, IncrementalUpdateEqualsFullRebuild) {
  const world::World w(kArea, 0.0, {world::Solid::box({1.25, 1.25, 0.25}, {0.5, 0.5, 0.5})});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  CostmapBuilder inc(kArea, 0.0, CostmapParams{});
  inc.build(map);
  // A new post seen by a sensor at (3, 3, 0.5).
  PointCloud post;
  for (int k = 0; k < 8; ++k)
    post.emplace_back(2.6f, 3.1f, 0.05f + k * 0.05f);
  const Vec3 origin(3.5, 3.5, 0.5);
  map.insertPointCloud(post, origin);
  inc.update(map, touchedRegion(post, origin));
  CostmapBuilder full(kArea, 0.0, CostmapParams{});
  full.build(map);
  const Costmap2D &a = inc.costmap(), &c = full.costmap();
  int diff = 0;
  for (std::size_t i = 0; i < a.cellCount(); ++i)
    diff += a.data()[i] != c.data()[i];
  EXPECT_EQ(diff, 0);
  EXPECT_GT(full.lethalCells(), 100u);
}

TEST(Costmap, KnownObstaclesExtendIntoUnknownButNotIntoKnownFreeAndDoNotChain) {
  // Floor seen for x in [0.5, 1.5), a post seen at cell (30, 40) (x 1.50..1.55), nothing east
  // of it: the post's unknown surroundings within the extension become obstacle cells.
  OccupancyMap map(0.05);
  PointCloud pts;
  for (int i = 10; i < 30; ++i) {
    for (int j = 10; j < 70; ++j)
      pts.emplace_back(0.025f + i * 0.05f, 0.025f + j * 0.05f, -0.02f);
  }
  for (int k = 1; k < 10; ++k)
    pts.emplace_back(1.525f, 2.025f, 0.025f + k * 0.05f);
  map.insertPointCloud(pts, {1.0, 2.0, 1.0});
  CostmapParams p;
  p.unknown_cost = 128;
  p.unknown_obstacle_extension = 0.3;
  CostmapBuilder with(kArea, 0.0, p);
  with.build(map);
  p.unknown_obstacle_extension = 0.0;
  CostmapBuilder without(kArea, 0.0, p);
  without.build(map);
  const Costmap2D& a = with.costmap();
  const Costmap2D& b = without.costmap();
  ASSERT_EQ(a.cost(30, 40), kLethalObstacle);
  ASSERT_FALSE(with.cellKnown(35, 40));
  ASSERT_TRUE(with.cellKnown(28, 40));
  EXPECT_EQ(a.cost(35, 40), kLethalObstacle);             // unknown, 0.25 m from the post
  EXPECT_EQ(a.cost(36, 40), kLethalObstacle);             // 0.30 m: the extension's edge
  EXPECT_EQ(a.cost(30, 46), kLethalObstacle);             // unknown, 0.30 m north of it
  EXPECT_EQ(b.cost(35, 40), inflationCost(0.25, p));      // off: only inflated
  EXPECT_NE(a.cost(37, 40), kLethalObstacle);             // 0.35 m: beyond the extension
  EXPECT_EQ(a.cost(37, 40), kInscribedInflatedObstacle);  // but inflated from it
  EXPECT_NE(a.cost(42, 40), kLethalObstacle);  // 0.6 m: within 0.3 m of an extension cell
  EXPECT_EQ(a.cost(28, 40), kInscribedInflatedObstacle);  // known floor 0.1 m away: inflated
  EXPECT_EQ(b.cost(28, 40), kInscribedInflatedObstacle);
  // Far from the post, unknown cells keep the unknown cost either way.
  EXPECT_EQ(a.cost(60, 10), 128);
  EXPECT_EQ(b.cost(60, 10), 128);
  // The extension is part of incremental updates too.
  CostmapBuilder inc(kArea, 0.0, with.params());
  OccupancyMap empty(0.05);
  inc.build(empty);
  inc.update(map, touchedRegion(pts, {1.0, 2.0, 1.0}));
  int diff = 0;
  for (std::size_t i = 0; i < a.cellCount(); ++i)
    diff += inc.costmap().data()[i] != a.data()[i];
  EXPECT_EQ(diff, 0);
}

TEST(InflationCost, MatchesCostmap2dFormula) {
  CostmapParams p;
  EXPECT_EQ(inflationCost(0.0, p), 254);
  EXPECT_EQ(inflationCost(0.175, p), 253);
  EXPECT_EQ(inflationCost(0.2, p), static_cast<int>(252 * std::exp(-3 * 0.025)));
  EXPECT_EQ(inflationCost(0.55, p), static_cast<int>(252 * std::exp(-3 * 0.375)));
  EXPECT_EQ(inflationCost(0.56, p), 0);
}

}  // namespace
}  // namespace morphnav::mapping
