// Distance field against analytic distances to a box; swept-sphere segment checks.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mapping/distance_field.hpp"
#include "mapping/occupancy_map.hpp"

namespace morphnav::mapping {
namespace {

using core::Vec3;

double boxDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}

// 12 random boxes in `area` on a ground plane, at 5 cm (draws from `rng`, in order: braces).
DistanceField randomBoxesField(const core::Aabb& area, std::mt19937& rng) {
  const core::Vec3 span = area.size();
  std::uniform_real_distribution<double> ux(0.0, span.x()), uy(0.0, span.y()), uz(0.0, span.z()),
      us(0.1, 0.8);
  std::vector<world::Solid> solids;
  for (int i = 0; i < 12; ++i) {
    solids.push_back(
        world::Solid::box(area.min + Vec3{ux(rng), uy(rng), uz(rng)}, {us(rng), us(rng), us(rng)}));
  }
  const world::World w(area, 0.0, solids);
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  return DistanceField::fromMap(map, area);
}

const core::Aabb kArea{{0, 0, 0}, {6, 5, 3}};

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

// blocksClear() may only say "clear" when distance() >= radius at every point of the segment:
// checked against dense sampling (1 mm) on random segments among random boxes, in all
// directions and lengths, including segments that graze the boxes and the ground layer.
TEST(DistanceField, BlockCertificateImpliesClearance) {
  const core::Aabb area = kArea;
  std::mt19937 rng(7);
  const DistanceField f = randomBoxesField(area, rng);
  std::uniform_real_distribution<double> u01(0.0, 1.0), ulen(0.0, 2.0);
  int certified = 0, refused_but_clear = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 a(0.1 + 5.8 * u01(rng), 0.1 + 4.8 * u01(rng), 0.1 + 2.8 * u01(rng));
    const Vec3 dir = Vec3(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5).normalized();
    const Vec3 b = (a + ulen(rng) * dir).cwiseMax(area.min).cwiseMin(area.max);
    const double radius = 0.1 + 0.5 * u01(rng);
    const double len = (b - a).norm();
    bool dense_clear = true;
    for (double t = 0.0; t <= len && dense_clear; t += 0.001)
      dense_clear = f.distance(a + (len > 0 ? t / len : 0.0) * (b - a)) >= radius;
    dense_clear = dense_clear && f.distance(b) >= radius;
    if (f.blocksClear(a, b, radius)) {
      ++certified;
      EXPECT_TRUE(dense_clear) << a.transpose() << " -> " << b.transpose() << " r " << radius;
      EXPECT_TRUE(f.segmentClear(a, b, radius));
    } else if (dense_clear) {
      ++refused_but_clear;
    }
  }
  // The certificate is useful (decides many clear segments) but only sufficient.
  EXPECT_GT(certified, 400);
  EXPECT_GT(refused_but_clear, 0);
}

// clearBall(p, r): distance() >= r at every point within it (checked at random points and on
// the ball's surface, around random points among random boxes), and never smaller than the
// bound through distance() alone.
TEST(DistanceField, ClearBallHoldsTheRadius) {
  const core::Aabb area = kArea;
  std::mt19937 rng(3);
  const DistanceField f = randomBoxesField(area, rng);
  std::uniform_real_distribution<double> u01(0.0, 1.0), ux(0.0, 6.0), uy(0.0, 5.0), uz(0.0, 3.0);
  int balls = 0, checked = 0, tight = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 p(ux(rng), uy(rng), uz(rng));
    const double radius = 0.05 + 0.5 * u01(rng);
    const double ball = f.clearBall(p, radius);
    if (f.distance(p) > 0.0) {  // distance() is clamped at 0 below sqrt(3) res of EDT
      EXPECT_GE(ball, f.distance(p) - radius - std::sqrt(3.0) * 0.05 - 1e-12) << p.transpose();
    }
    if (ball <= 0.0) continue;
    ++balls;
    for (int s = 0; s < 40; ++s) {
      const Vec3 dir = Vec3(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5).normalized();
      const Vec3 q = p + (s < 20 ? ball : ball * std::cbrt(u01(rng))) * dir;
      if (!area.contains(q)) continue;
      ++checked;
      const double d = f.distance(q);
      EXPECT_GE(d, radius) << p.transpose() << " ball " << ball << " q " << q.transpose();
      tight += d < radius + 0.1 ? 1 : 0;
    }
  }
  EXPECT_GT(balls, 500);
  EXPECT_GT(checked, 10000);
  EXPECT_GT(tight, 100);  // the surfaces come close to the limit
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
