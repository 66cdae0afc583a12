// Ray casting and collision checks against analytic answers.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <thread>

#include "world/world.hpp"

namespace morphnav::world {
namespace {

using core::Vec2;
using core::Vec3;

const core::Aabb kBounds{{-10, -10, 0}, {10, 10, 4}};

TEST(WorldRaycast, GroundPlaneDistanceIsHeightOverCosine) {
  const World w(kBounds, 0.25, {});
  const Vec3 d = Vec3(1, 0, -1).normalized();
  const auto hit = w.raycast({0, 0, 2.25}, d, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(hit->object_id, -1);
  EXPECT_NEAR(hit->point.x(), 2.0, 1e-12);
  EXPECT_NEAR(hit->point.z(), 0.25, 1e-12);
  EXPECT_NEAR(hit->surface_uv.x(), 2.0, 1e-12);
  EXPECT_FALSE(w.raycast({0, 0, 2.25}, d, 2.8));             // max range shorter than the hit
  EXPECT_FALSE(w.raycast({0, 0, 2.25}, Vec3::UnitX(), 50));  // parallel: no hit
}

TEST(WorldRaycast, AxisAlignedBoxFacesAndNormals) {
  const World w(kBounds, 0.0, {Solid::box({3, 0, 1}, {2, 1, 2})});  // x in [2, 4]
  const auto hit = w.raycast({0, 0, 1}, Vec3::UnitX(), 10);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->distance, 2.0);
  EXPECT_EQ(hit->object_id, 0);
  EXPECT_EQ(hit->normal, Vec3(-1, 0, 0));
  EXPECT_NEAR(hit->surface_uv.x(), 0.5, 1e-12);  // local y + half width
  EXPECT_NEAR(hit->surface_uv.y(), 1.0, 1e-12);  // local z + half height
  // From above onto the top face (z = 2).
  const auto top = w.raycast({3.2, 0.1, 3.5}, -Vec3::UnitZ(), 10);
  ASSERT_TRUE(top);
  EXPECT_DOUBLE_EQ(top->distance, 1.5);
  EXPECT_EQ(top->normal, Vec3::UnitZ());
  // From the far side.
  const auto back = w.raycast({9, 0.2, 0.5}, -Vec3::UnitX(), 10);
  ASSERT_TRUE(back);
  EXPECT_DOUBLE_EQ(back->distance, 5.0);
  EXPECT_EQ(back->normal, Vec3::UnitX());
  // Passing above it hits the ground far away or nothing.
  EXPECT_FALSE(w.raycast({0, 0, 2.5}, Vec3::UnitX(), 10));
}

TEST(WorldRaycast, RotatedBoxCornerDistance) {
  // A unit square rotated by 45 deg: its corner points at -x, sqrt(0.5) from the centre.
  const World w(kBounds, 0.0, {Solid::box({5, 0, 1}, {1, 1, 2}, std::numbers::pi / 4)});
  const auto hit = w.raycast({0, 0.2, 1}, Vec3::UnitX(), 10);
  ASSERT_TRUE(hit);
  // Face through the corner (5 - sqrt(.5), 0) with slope 1: x = 5 - sqrt(.5) + |y|.
  EXPECT_NEAR(hit->distance, 5.0 - std::sqrt(0.5) + 0.2, 1e-12);
  EXPECT_NEAR(hit->normal.x(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(hit->normal.y(), std::sqrt(0.5), 1e-12);
  // A ray just outside the rotated square's reach misses it.
  EXPECT_FALSE(w.raycast({0, 0.72, 1}, Vec3::UnitX(), 10));
}

TEST(WorldRaycast, CylinderSideAndCap) {
  const World w(kBounds, 0.0, {Solid::cylinder({4, 0}, 0.5, 0.0, 2.0)});
  const auto side = w.raycast({0, 0.3, 1}, Vec3::UnitX(), 10);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->distance, 4.0 - std::sqrt(0.25 - 0.09), 1e-12);
  EXPECT_NEAR(side->normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(side->normal.y(), 0.3 / 0.5, 1e-12);
  const auto cap = w.raycast({4.1, 0.1, 3}, -Vec3::UnitZ(), 10);
  ASSERT_TRUE(cap);
  EXPECT_DOUBLE_EQ(cap->distance, 1.0);
  EXPECT_EQ(cap->normal, Vec3::UnitZ());
  EXPECT_FALSE(w.raycast({0, 0.51, 1}, Vec3::UnitX(), 10));
  // Oblique ray towards the axis: hits side at (3.5, 0, z).
  const Vec3 d = Vec3(1, 0, 0.25).normalized();
  const auto ob = w.raycast({0, 0, 0.5}, d, 10);
  ASSERT_TRUE(ob);
  EXPECT_NEAR(ob->point.x(), 3.5, 1e-12);
  EXPECT_NEAR(ob->point.z(), 0.5 + 3.5 * 0.25, 1e-12);
}

TEST(WorldRaycast, OriginInsideSolidHitsAtZero) {
  const World w(kBounds, 0.0, {Solid::box({0, 0, 1}, {2, 2, 2})});
  const auto hit = w.raycast({0, 0, 1}, Vec3::UnitX(), 10);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->distance, 0.0);
  EXPECT_EQ(hit->object_id, 0);
}

TEST(WorldRaycast, NearestOfManyEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-8, 8), s(0.1, 1.5), z(0.0, 2.0), yaw(-3, 3);
  std::vector<Solid> solids;
  for (int i = 0; i < 200; ++i) {
    if (i % 3 == 0) {
      solids.push_back(Solid::cylinder({u(rng), u(rng)}, 0.5 * s(rng), 0.0, z(rng) + 0.2));
    } else {
      solids.push_back(Solid::box({u(rng), u(rng), z(rng)}, {s(rng), s(rng), s(rng)}, yaw(rng)));
    }
  }
  const World all(kBounds, 0.0, solids);
  std::vector<World> singles;
  for (const Solid& sd : solids)
    singles.emplace_back(kBounds, -100.0, std::vector<Solid>{sd});
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 500; ++k) {
    const Vec3 o(u(rng), u(rng), z(rng) + 0.5);
    const Vec3 d = Vec3(n(rng), n(rng), n(rng)).normalized();
    double expect = d.z() < 0 ? -o.z() / d.z() : 1e9;
    int expect_id = -1;
    for (std::size_t i = 0; i < singles.size(); ++i) {
      const auto h = singles[i].raycast(o, d, 30);
      if (h && h->distance < expect) {
        expect = h->distance;
        expect_id = static_cast<int>(i);
      }
    }
    const auto got = all.raycast(o, d, 30);
    if (expect > 30) {
      EXPECT_FALSE(got);
      continue;
    }
    ASSERT_TRUE(got);
    EXPECT_NEAR(got->distance, expect, 1e-9);
    if (got->distance > 0) {
      EXPECT_EQ(got->object_id, expect_id);
    }
  }
}

TEST(WorldRaycast, ConcurrentQueriesAgree) {
  const World w(kBounds, 0.0,
                {Solid::box({3, 0, 1}, {2, 1, 2}), Solid::cylinder({-3, 0}, 1, 0, 3)});
  std::vector<std::thread> threads;
  std::vector<int> failures(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 20000; ++i) {
        const auto h = w.raycast({0, 0, 1}, (t % 2 ? -1.0 : 1.0) * Vec3::UnitX(), 10);
        if (!h || std::abs(h->distance - 2.0) > 1e-12) ++failures[t];
      }
    });
  }
  for (auto& th : threads)
    th.join();
  for (int f : failures)
    EXPECT_EQ(f, 0);
}

TEST(WorldCollision, OrientedBoxAgainstBoxCylinderGroundAndPlatformTop) {
  const World w(
      kBounds, 0.0,
      {Solid::box({0, 0, 0.6}, {2, 2, 1.2}, 0.0, true), Solid::cylinder({5, 0}, 0.5, 0, 2)});
  const Vec3 ugv(0.35, 0.175, 0.175);
  EXPECT_FALSE(w.boxCollides({0, 0, 1.2 + 0.175}, ugv, 0.3));  // resting on the platform top
  EXPECT_TRUE(w.boxCollides({0, 0, 1.2 + 0.17}, ugv, 0.3));    // sunk 5 mm into it
  EXPECT_FALSE(w.boxCollides({-3, 0, 0.175}, ugv, 0.0));       // on the ground
  EXPECT_TRUE(w.boxCollides({-3, 0, 0.17}, ugv, 0.0));         // below the ground plane
  EXPECT_TRUE(w.boxCollides({1.3, 0, 0.5}, ugv, 0.0));         // overlaps the platform side
  EXPECT_FALSE(w.boxCollides({1.36, 0, 0.5}, ugv, 0.0));       // 1 cm clear
  // Rotated by 90 deg the box's long side is along y, so it clears the platform at x = 1.18.
  EXPECT_FALSE(w.boxCollides({1.18, 0, 0.5}, ugv, std::numbers::pi / 2));
  EXPECT_TRUE(w.boxCollides({5, 0.6, 1}, ugv, 0.0));  // cylinder within 0.5 + 0.175
  EXPECT_FALSE(w.boxCollides({5, 0.68, 1}, ugv, 0.0));
  EXPECT_TRUE(w.pointOccupied({5, 0.4, 1}));
  EXPECT_FALSE(w.pointOccupied({5, 0.6, 1}));
}

TEST(WorldSurface, PlatformTopIsTheSurfaceHeight) {
  const World w(kBounds, 0.1,
                {Solid::box({0, 0, 0.6}, {2, 2, 1.2}, std::numbers::pi / 4, true),
                 Solid::box({5, 5, 1}, {1, 1, 2})});
  EXPECT_DOUBLE_EQ(w.surfaceHeightAt(0, 0), 1.2);
  EXPECT_DOUBLE_EQ(w.surfaceHeightAt(1.3, 0), 1.2);    // inside the rotated square (reach 1.414)
  EXPECT_DOUBLE_EQ(w.surfaceHeightAt(1.0, 1.0), 0.1);  // outside it
  EXPECT_DOUBLE_EQ(w.surfaceHeightAt(5, 5), 0.1);      // obstacles are not drivable
  EXPECT_EQ(w.platformIds(), std::vector<int>{0});
  EXPECT_EQ(w.obstacleIds(), std::vector<int>{1});
}

}  // namespace
}  // namespace morphnav::world
