// SphereClearance: its certificates (clear voxels, clear boxes) may only say "clear" where
// DistanceField's sphere trace agrees, and they must decide most of what they are for.

#include "mapping/sphere_clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mapping/occupancy_map.hpp"

namespace morphnav::mapping {
namespace {

using core::Vec3;

// voxelsClear() may only say "clear" when the sphere trace agrees (it is a certificate for
// traceClear()), on random segments among random boxes and on adversarial ones: endpoints on
// voxel faces, edges and corners, axis-aligned segments lying in voxel face planes, and
// segments along the bounds. It must also be useful: decide most clear segments near
// obstacles that the block certificate cannot.
TEST(SphereClearance, VoxelCertificateImpliesTheTracePasses) {
  const core::Aabb area{{0, 0, 0}, {6, 5, 3}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 6.0), uy(0.0, 5.0), uz(0.0, 3.0), us(0.1, 0.8);
  std::vector<world::Solid> solids;
  for (int i = 0; i < 12; ++i)
    solids.push_back(world::Solid::box({ux(rng), uy(rng), uz(rng)}, {us(rng), us(rng), us(rng)}));
  const world::World w(area, 0.0, solids);
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  const DistanceField f = DistanceField::fromMap(map, area);
  // One SphereClearance per radius (they are per radius), a segment set each.
  std::vector<SphereClearance> radii;
  for (double r : {0.1, 0.22, 0.35, 0.495, 0.6})
    radii.emplace_back(f, r);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(radii.size()) - 1);
  std::uniform_real_distribution<double> u01(0.0, 1.0), ulen(0.0, 2.0);
  std::uniform_int_distribution<int> vx(0, 120), vy(0, 100), vz(0, 60), kind(0, 3);
  // A coordinate on the voxel lattice (faces at multiples of 0.05 from the origin, which is
  // -0.05 here: the grid is padded by one voxel).
  auto onLattice = [](int v) { return -0.05 + 0.05 * v; };
  int certified = 0, near_clear = 0, near_certified = 0;
  for (int k = 0; k < 20000; ++k) {
    Vec3 a, b;
    const int what = kind(rng);
    switch (what) {
      case 0: {  // random
        a = Vec3(6 * u01(rng), 5 * u01(rng), 3 * u01(rng));
        const Vec3 dir = Vec3(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5).normalized();
        b = (a + ulen(rng) * dir).cwiseMax(area.min).cwiseMin(area.max);
        break;
      }
      case 1:  // both ends on voxel corners
        a = Vec3(onLattice(vx(rng)), onLattice(vy(rng)), onLattice(vz(rng)));
        b = Vec3(onLattice(vx(rng)), onLattice(vy(rng)), onLattice(vz(rng)));
        break;
      case 2: {  // axis-aligned inside a voxel face plane
        a = Vec3(6 * u01(rng), 5 * u01(rng), onLattice(vz(rng)));
        b = a;
        b.x() = 6 * u01(rng);
        break;
      }
      default: {  // along the bounds (a face of the box)
        a = Vec3(6 * u01(rng), 5 * u01(rng), 3.0);
        b = Vec3(6 * u01(rng), 5 * u01(rng), 3.0);
        break;
      }
    }
    a = a.cwiseMax(area.min).cwiseMin(area.max);
    b = b.cwiseMax(area.min).cwiseMin(area.max);
    const SphereClearance& sc = radii[static_cast<std::size_t>(pick(rng))];
    const double radius = sc.radius();
    const bool traced = f.traceClear(a, b, radius) && f.traceClear(b, a, radius);
    if (sc.voxelsClear(a, b)) {
      ++certified;
      EXPECT_TRUE(f.traceClear(a, b, radius)) << a.transpose() << " -> " << b.transpose();
      EXPECT_TRUE(f.segmentClear(a, b, radius));
    }
    if (what == 0 && traced && !f.blocksClear(a, b, radius)) {
      ++near_clear;
      near_certified += sc.voxelsClear(a, b) ? 1 : 0;
    }
  }
  EXPECT_GT(certified, 2000);
  EXPECT_GT(near_clear, 200);
  // Most of the random clear segments that blocks cannot decide.
  EXPECT_GT(near_certified, near_clear * 3 / 4) << near_certified << " of " << near_clear;
  // Exact voxel edges and the bounds are refused ("unknown"), never certified.
  const SphereClearance thin(f, 0.01);
  EXPECT_FALSE(
      thin.voxelsClear({onLattice(10), onLattice(10), 2.0}, {onLattice(40), onLattice(10), 2.0}));
  EXPECT_FALSE(thin.voxelsClear({1.0, 1.0, 3.0}, {2.0, 1.0, 3.0}));
}

}  // namespace
}  // namespace morphnav::mapping
