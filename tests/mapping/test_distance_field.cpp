// Distance field against analytic distances to a box; swept-sphere segment checks.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mapping/distance_field.hpp"
#include "mapping/occupancy_map.hpp"

namespace morphnav::mapping {
namespace {

using core::Vec3;

double boxDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}

TEST(DistanceField, BoundsAnalyticDistanceToABox) {
  const core::Aabb area{{0, 0, 0}, {4, 4, 3}};
  const Vec3 lo(1.5, 1.5, 0.5), hi(2.5, 2.0, 1.5);
  const world::World w(area, -10.0, {world::Solid::box(0.5 * (lo + hi), hi - lo)});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, false);
  const DistanceField f = DistanceField::fromMap(map, area);
  const DistanceField coarse = DistanceField::fromMap(map, area, false, 0.1);
  EXPECT_EQ(coarse.sizeX(), 42);
  EXPECT_EQ(f.sizeX(), 82);  // one voxel of padding per side
  EXPECT_EQ(f.sizeZ(), 62);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(0.01, 3.99), uz(0.01, 2.99);
  const double slack = std::sqrt(3.0) * 0.05;
  for (int i = 0; i < 5000; ++i) {
    const Vec3 p(ux(rng), ux(rng), uz(rng));
    const double truth = boxDistance(p, lo, hi);
    const double d = f.distance(p);
    EXPECT_LE(d, truth + 1e-5) << p.transpose();
    EXPECT_GE(d, truth - slack - 1e-5) << p.transpose();
    const double dc = coarse.distance(p);
    EXPECT_LE(dc, truth + 1e-5) << p.transpose();
    EXPECT_GE(dc, truth - 2 * std::sqrt(3.0) * 0.1 - 1e-5) << p.transpose();
  }
  EXPECT_EQ(f.distance({-1, 0, 0}), 0.0);                           // outside the bounds
  EXPECT_NEAR(f.voxelDistance({2.025, 1.775, 2.025}), 0.55, 1e-6);  // to the top voxel centre
}

TEST(DistanceField, SweptSphereSegments) {
  const core::Aabb area{{0, 0, 0}, {6, 4, 3}};
  // A thin wall x in [3, 3.1], full height up to 1 m.
  const world::World w(area, 0.0, {world::Solid::box({3.05, 2, 0.5}, {0.1, 4, 1.0})});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  const DistanceField f = DistanceField::fromMap(map, area);
  EXPECT_FALSE(f.segmentClear({1, 2, 0.5}, {5, 2, 0.5}, 0.01));  // through the wall
  EXPECT_TRUE(f.segmentClear({1, 2, 1.6}, {5, 2, 1.6}, 0.4));    // 0.6 m above its top
  EXPECT_FALSE(f.segmentClear({1, 2, 1.6}, {5, 2, 1.6}, 0.65));  // sphere grazes it
  EXPECT_TRUE(f.segmentClear({1, 1, 1.5}, {1, 3, 1.5}, 0.3));    // parallel, far from it
  EXPECT_FALSE(f.segmentClear({1, 1, 0.2}, {1, 3, 0.2}, 0.3));   // too close to the ground
  EXPECT_TRUE(f.segmentClear({1, 1, 1.5}, {1, 1, 1.5}, 0.3));    // a point
}

TEST(DistanceField, UnknownSpaceCanBlock) {
  OccupancyMap map(0.1);
  PointCloud pts{{1.0f, 0.05f, 0.05f}};
  map.insertPointCloud(pts, {0.05, 0.05, 0.05});
  const core::Aabb area{{0, 0, 0}, {2, 2, 2}};
  const DistanceField open = DistanceField::fromMap(map, area, false);
  const DistanceField safe = DistanceField::fromMap(map, area, true);
  EXPECT_GT(open.distance({1.0, 1.5, 1.5}), 1.0);
  EXPECT_EQ(safe.distance({1.0, 1.5, 1.5}), 0.0);          // never observed
  EXPECT_GT(safe.voxelDistance({0.45, 0.05, 0.05}), 0.0);  // on the observed ray
}

}  // namespace
}  // namespace morphnav::mapping
