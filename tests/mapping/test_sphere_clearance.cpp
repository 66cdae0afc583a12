// SphereClearance: its certificates (clear voxels, clear boxes) may only say "clear" where
// DistanceField's sphere trace agrees, and they must decide most of what they are for.

#include "mapping/sphere_clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "mapping/occupancy_map.hpp"

namespace morphnav::mapping {
namespace {

using core::Vec3;

// --- Boxes -------------------------------------------------------------------------------

constexpr double kRes = 0.05;
constexpr double kBlockSize = 4 * kRes;  // the field's 4x4x4-voxel blocks
const double kVoxelSlack = std::sqrt(3.0) * kRes;

bool isEmpty(const core::Aabb& b) {
  return (b.min.array() > b.max.array()).any();
}

// The usual test world, and a long one (81 blocks of 0.2 m along x, more than a 64-bit word
// of blocks): boxes far from the origin and long segments.
const core::Aabb kArea{{0, 0, 0}, {6, 5, 3}};
const core::Aabb kWideArea{{0, 0, 0}, {16, 2.5, 2}};

// A point in `area`; in the long one, half of them within 2 m of x = 12.75 (where block 64
// starts: -0.05 + 64 * 0.2).
Vec3 samplePoint(const core::Aabb& area, std::mt19937& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Vec3 p = area.min + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(area.size());
  if (area.max.x() > 12.75 && u01(rng) < 0.5) p.x() = 10.75 + 4.0 * u01(rng);
  return p;
}

// `count` random boxes strictly inside `area` (no solid reaches the padding voxels outside
// it), on a ground plane at z = 0.
DistanceField randomBoxesField(std::uint32_t seed, const core::Aabb& area, int count = 12) {
  std::mt19937 rng(seed);
  const Vec3 span = area.size();
  std::uniform_real_distribution<double> u01(0.0, 1.0), us(0.1, 0.8);
  std::vector<world::Solid> solids;
  for (int i = 0; i < count; ++i) {
    const Vec3 c(0.5 + (span.x() - 1.0) * u01(rng), 0.5 + (span.y() - 1.0) * u01(rng),
                 0.5 + (span.z() - 1.0) * u01(rng));
    solids.push_back(world::Solid::box(area.min + c, {us(rng), us(rng), us(rng)}));
  }
  const world::World w(area, 0.0, solids);
  OccupancyMap map(kRes);
  map.fillFromWorld(w, true);
  return DistanceField::fromMap(map, area);
}

// Calls f(q) for one point in every voxel a box overlaps (voxel centres, the box's edges
// being block boundaries + 1 µm or the field bounds, which are voxel-aligned here), then the
// 8 corners, 12 edge midpoints, 6 face centres and the centre. distance() is constant over a voxel,
// so this covers every value distance() takes inside the box.
template <typename F>
void forEveryVoxelOf(const core::Aabb& box, F f) {
  auto axis = [&](int d) {
    std::vector<double> v;
    for (double t = box.min[d] + 0.5 * kRes; t < box.max[d]; t += kRes)
      v.push_back(t);
    v.push_back(box.max[d]);
    return v;
  };
  const auto xs = axis(0), ys = axis(1), zs = axis(2);
  for (double z : zs) {
    for (double y : ys) {
      for (double x : xs)
        f(Vec3(x, y, z));
    }
  }
  for (int c = 0; c < 27; ++c) {
    Vec3 q;
    for (int d = 0; d < 3; ++d) {
      const int s = (c / (d == 0 ? 1 : d == 1 ? 3 : 9)) % 3;
      q[d] = s == 0 ? box.min[d] : s == 1 ? 0.5 * (box.min[d] + box.max[d]) : box.max[d];
    }
    f(q);
  }
}

// The certificate: distance() >= radius everywhere inside a non-empty box (every voxel, plus
// random points), and segmentClear() / blocksClear() for random pairs of points inside it. The
// box contains p, stays within reach + one block of p and inside the bounds, and is empty
// exactly when p's own block fails the blocksClear() test (checked as the one-point segment
// p -> p, which visits only p's block).
TEST(SphereClearance, BoxesAreClearContainTheirPointAndStayWithinReach) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int boxes = 0, empties = 0, large = 0, samples = 0, unsound = 0, pairs = 0;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const core::Aabb area = seed <= 3 ? kArea : kWideArea;
    const DistanceField f = randomBoxesField(seed, area, seed <= 3 ? 12 : 30);
    for (int trial = 0; trial < 3; ++trial) {
      const double radius = 0.1 + 0.5 * u01(rng);
      const SphereClearance cb(f, radius);
      for (int k = 0; k < 40; ++k) {
        const Vec3 p = samplePoint(area, rng);
        const double reach = 0.1 + 1.4 * u01(rng);
        const core::Aabb box = cb.box(p, reach);
        const std::string where = "seed " + std::to_string(seed) + " r " + std::to_string(radius) +
                                  " reach " + std::to_string(reach);
        ASSERT_EQ(isEmpty(box), !f.blocksClear(p, p, radius)) << p.transpose() << " " << where;
        if (isEmpty(box)) {
          ++empties;
          EXPECT_TRUE((box.min.array() > box.max.array()).all());  // min > max componentwise
          continue;
        }
        ++boxes;
        EXPECT_TRUE(box.contains(p)) << p.transpose() << " " << where;
        for (int d = 0; d < 3; ++d) {
          EXPECT_GE(box.min[d], p[d] - reach - kBlockSize - 1e-9) << where;
          EXPECT_LE(box.max[d], p[d] + reach + kBlockSize + 1e-9) << where;
          EXPECT_GE(box.min[d], area.min[d]) << where;
          EXPECT_LE(box.max[d], area.max[d]) << where;
        }
        if (box.size().prod() > 1.0) ++large;
        Vec3 worst = p;
        double worst_d = std::numeric_limits<double>::infinity();
        auto check = [&](const Vec3& q) {
          ++samples;
          const double d = f.distance(q);
          if (d < worst_d) {
            worst_d = d;
            worst = q;
          }
        };
        forEveryVoxelOf(box, check);
        for (int s = 0; s < 200; ++s)
          check(box.min + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(box.size()));
        if (worst_d < radius) ++unsound;
        EXPECT_GE(worst_d, radius) << "box " << box.min.transpose() << " .. " << box.max.transpose()
                                   << " around " << p.transpose() << " " << where << ": distance "
                                   << worst_d << " at " << worst.transpose();
        for (int s = 0; s < 20; ++s) {
          const Vec3 a = box.min + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(box.size());
          const Vec3 b = box.min + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(box.size());
          ++pairs;
          EXPECT_TRUE(f.segmentClear(a, b, radius)) << a.transpose() << " -> " << b.transpose();
          EXPECT_TRUE(f.blocksClear(a, b, radius)) << a.transpose() << " -> " << b.transpose();
        }
        // Opposite corners: the longest segments a box certifies.
        EXPECT_TRUE(f.segmentClear(box.min, box.max, radius)) << where;
        EXPECT_TRUE(f.blocksClear(box.min, box.max, radius)) << where;
      }
    }
  }
  EXPECT_EQ(unsound, 0);
  // The sampling saw both outcomes and boxes of some size.
  EXPECT_GT(boxes, 150);
  EXPECT_GT(empties, 10);
  EXPECT_GT(large, 20);
  EXPECT_GT(samples, 1'000'000);
  EXPECT_GT(pairs, 3000);
}

// Tightness, the other side of soundness: every face of a box that stopped neither at `reach`
// nor at the bounds faces a layer of blocks (one block thick, across the box's full extent)
// containing a voxel that fails the blocksClear() threshold, i.e. where distance() < radius.
// Found by sampling every voxel of that layer, not through the class's block table: a box
// grown one block farther on that face would contain that voxel (and fail the soundness test
// above); one that stopped a block early would find no such voxel here.
TEST(SphereClearance, BoxFacesStopAtTheFirstBlockedLayer) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int faces = 0, at_limit = 0;
  for (std::uint32_t seed = 4; seed <= 7; ++seed) {
    const core::Aabb area = seed <= 6 ? kArea : kWideArea;
    const DistanceField f = randomBoxesField(seed, area, seed <= 6 ? 12 : 30);
    for (double radius : {0.12, 0.3, 0.5}) {
      const double need = radius + kVoxelSlack;
      const SphereClearance cb(f, radius);
      for (int k = 0; k < 40; ++k) {
        const Vec3 p = samplePoint(area, rng);
        const double reach = 0.3 + 2.0 * u01(rng);
        const core::Aabb box = cb.box(p, reach);
        if (isEmpty(box)) continue;
        for (int face = 0; face < 6; ++face) {
          const int d = face / 2;
          const bool up = face % 2 == 1;
          // The face's block boundary (the box is shrunk by 1 µm).
          const double edge = up ? box.max[d] + 1e-6 : box.min[d] - 1e-6;
          const bool at_reach = up ? edge > p[d] + reach - 1e-7 : edge < p[d] - reach + 1e-7;
          const bool at_bounds = up ? edge > area.max[d] - 1e-7 : edge < area.min[d] + 1e-7;
          if (at_reach || at_bounds) {
            ++at_limit;
            continue;
          }
          ++faces;
          // The next layer, clamped to the bounds (the solids stay inside them, so a padding
          // voxel outside is never closer to an obstacle than its neighbour inside).
          core::Aabb layer = box;
          if (up) {
            layer.min[d] = edge + 1e-6;
            layer.max[d] = std::min(edge + kBlockSize, area.max[d]) - 1e-6;
          } else {
            layer.min[d] = std::max(edge - kBlockSize, area.min[d]) + 1e-6;
            layer.max[d] = edge - 1e-6;
          }
          double min_vd = std::numeric_limits<double>::infinity();
          forEveryVoxelOf(layer,
                          [&](const Vec3& q) { min_vd = std::min(min_vd, f.voxelDistance(q)); });
          EXPECT_LT(min_vd, need) << "face " << face << " of " << box.min.transpose() << " .. "
                                  << box.max.transpose() << " around " << p.transpose()
                                  << " could grow (seed " << seed << ", r " << radius << ", reach "
                                  << reach << ")";
        }
      }
    }
  }
  EXPECT_GT(faces, 300);
  EXPECT_GT(at_limit, 50);
}

// A point whose own block fails gives an empty box, even where the point itself is clear
// enough: the box is made of whole passing blocks.
TEST(SphereClearance, BoxIsEmptyWhenThePointsOwnBlockFails) {
  const core::Aabb area{{0, 0, 0}, {4, 4, 3}};
  // A wall x in [2, 2.1]: occupied voxel centres from x = 2.025; blocks [1.55, 1.75] and
  // [1.75, 1.95] in x.
  const world::World w(area, 0.0, {world::Solid::box({2.05, 2.0, 1.5}, {0.1, 4.0, 3.0})});
  OccupancyMap map(kRes);
  map.fillFromWorld(w, true);
  const DistanceField f = DistanceField::fromMap(map, area);
  const double radius = 0.15;  // a block passes when all its voxel centres are >= 0.2366 away
  const SphereClearance cb(f, radius);
  // Right next to the wall: distance() < radius.
  const Vec3 near(1.93, 2.0, 1.5);
  ASSERT_LT(f.distance(near), radius);
  EXPECT_TRUE(isEmpty(cb.box(near, 1.0)));
  EXPECT_TRUE(isEmpty(cb.box({2.05, 2.0, 1.5}, 1.0)));  // inside the wall
  EXPECT_TRUE(isEmpty(cb.box({1.0, 2.0, 0.05}, 1.0)));  // at the ground
  EXPECT_TRUE(isEmpty(cb.box({-0.5, 2.0, 1.5}, 1.0)));  // outside the bounds
  // x = 1.76: its voxel (centre 1.775) is 0.25 m from the wall, distance() = 0.25 - sqrt(3)
  // 0.05 = 0.163 > radius, but its block's voxel at 1.925 is only 0.1 m away: no box.
  const Vec3 clear_but_blocked(1.76, 2.0, 1.5);
  ASSERT_GT(f.distance(clear_but_blocked), radius);
  EXPECT_TRUE(isEmpty(cb.box(clear_but_blocked, 1.0)));
  // In the block before (voxel centres <= 1.725, 0.3 m away), a box up to that block's edge.
  const core::Aabb box = cb.box({1.7, 2.0, 1.5}, 1.0);
  ASSERT_FALSE(isEmpty(box));
  EXPECT_NEAR(box.max.x(), 1.75 - 1e-6, 1e-9);
}

// Near a long wall the box stretches along it while the clearance ball around the point stays
// tiny. A corridor between two full-height walls along x (y in [0.9, 1.0] and [2.0, 2.1]) on
// the ground; voxel / block boundaries lie at -0.05 + 0.05 i / -0.05 + 0.2 i. With radius 0.2
// a block passes when its voxel centres are all >= 0.2 + sqrt(3) 0.05 = 0.2866 from the
// nearest occupied voxel centre: across the corridor that is y in [1.35, 1.75] (the blocks
// [1.15, 1.35] and [1.75, 1.95] have voxel centres 0.2 and 0.1 from a wall), above the ground
// z >= 0.35 (block [0.15, 0.35] has a centre 0.2 from the ground layer's, z = -0.025).
TEST(SphereClearance, BoxStretchesAlongAWall) {
  const core::Aabb area{{0, 0, 0}, {10, 3, 3}};
  const world::World w(area, 0.0,
                       {world::Solid::box({5.0, 0.95, 1.5}, {8.0, 0.1, 3.0}),
                        world::Solid::box({5.0, 2.05, 1.5}, {8.0, 0.1, 3.0})});
  OccupancyMap map(kRes);
  map.fillFromWorld(w, true);
  const DistanceField f = DistanceField::fromMap(map, area);
  const double radius = 0.2;
  const SphereClearance cb(f, radius);
  // 0.3 m from the upper wall's voxel centres: just above the limit of its block.
  const Vec3 p(5.0, 1.7, 1.5);
  EXPECT_NEAR(f.distance(p), 0.3 - kVoxelSlack, 1e-6);
  EXPECT_LT(f.distance(p) - radius, 0.02);  // the clearance ball around p: ~1.3 cm

  const core::Aabb wide = cb.box(p, 6.0);
  ASSERT_FALSE(isEmpty(wide));
  const double m = 1e-6;
  EXPECT_NEAR(wide.min.x(), 0.0 + m, 1e-9);   // along the walls and past their ends, to the
  EXPECT_NEAR(wide.max.x(), 10.0 - m, 1e-9);  // bounds
  EXPECT_NEAR(wide.min.y(), 1.35 + m, 1e-9);
  EXPECT_NEAR(wide.max.y(), 1.75 - m, 1e-9);
  EXPECT_NEAR(wide.min.z(), 0.35 + m, 1e-9);
  EXPECT_NEAR(wide.max.z(), 3.0 - m, 1e-9);
  EXPECT_GT(wide.size().x(), 20 * wide.size().y());
  EXPECT_TRUE(f.segmentClear({0.1, 1.7, 1.5}, {9.9, 1.7, 1.5}, radius));

  // With reach 1 the box ends at the blocks containing p.x -+ 1 (u = (5 + 0.05) / 0.2 =
  // 25.25: blocks 20 .. 30, x in [3.95, 6.15]) and p.z + 1 (blocks up to 12, z <= 2.55).
  const core::Aabb near = cb.box(p, 1.0);
  ASSERT_FALSE(isEmpty(near));
  EXPECT_NEAR(near.min.x(), 3.95 + m, 1e-9);
  EXPECT_NEAR(near.max.x(), 6.15 - m, 1e-9);
  EXPECT_NEAR(near.min.y(), 1.35 + m, 1e-9);
  EXPECT_NEAR(near.max.y(), 1.75 - m, 1e-9);
  EXPECT_NEAR(near.min.z(), 0.35 + m, 1e-9);
  EXPECT_NEAR(near.max.z(), 2.55 - m, 1e-9);

  // A slightly larger sphere no longer fits the block next to the wall: the box loses that
  // layer (radius 0.22: 0.3066 > 0.3).
  const SphereClearance fatter(f, 0.22);
  EXPECT_TRUE(isEmpty(fatter.box(p, 6.0)));
  const core::Aabb lower = fatter.box({5.0, 1.5, 1.5}, 6.0);
  ASSERT_FALSE(isEmpty(lower));
  EXPECT_NEAR(lower.min.y(), 1.35 + m, 1e-9);
  EXPECT_NEAR(lower.max.y(), 1.55 - m, 1e-9);
}

// A box over more than 65536 blocks (the table's counts wrap at 2^16, so such emptiness
// tests are split): an open world of 80 x 70 x 20 blocks (1 m blocks at 0.25 m voxels) with
// a wall across it; from far away, with the reach covering the world, the box stops at the
// wall, its last growth steps testing some 90000 blocks at once.
TEST(SphereClearance, BoxOverMoreBlocksThanTheCountsHold) {
  constexpr double kCoarse = 0.25;
  const core::Aabb area{{0, 0, 0}, {80, 70, 20}};
  const world::World w(area, 0.0, {world::Solid::box({70.5, 35.0, 10.0}, {1.0, 70.0, 20.0})});
  OccupancyMap map(kCoarse);
  map.fillFromWorld(w, true);
  const DistanceField f = DistanceField::fromMap(map, area);
  const SphereClearance cb(f, 0.3);
  const core::Aabb box = cb.box({20.0, 35.0, 10.0}, 200.0);
  ASSERT_FALSE(isEmpty(box));
  const double m = 1e-6;
  EXPECT_NEAR(box.min.x(), 0.0 + m, 1e-9);
  EXPECT_NEAR(box.min.y(), 0.0 + m, 1e-9);
  EXPECT_NEAR(box.max.y(), 70.0 - m, 1e-9);
  EXPECT_NEAR(box.max.z(), 20.0 - m, 1e-9);
  // The wall's face x = 70 (voxel centres from 70.125): blocks of 1 m from -0.25; a block
  // clears when its voxel centres are >= 0.3 + sqrt(3) 0.25 = 0.733 away, so the box ends at
  // the block boundary 68.75 (centres up to 68.625, 1.5 m away; the next block's reach 69.625).
  EXPECT_NEAR(box.max.x(), 68.75 - m, 1e-9);
  EXPECT_GT(box.size().prod(), 65536.0);  // m^3, = blocks
}

// --- Voxels ------------------------------------------------------------------------------

// voxelsVerdict() may only say "clear" when the sphere trace passes and "blocked" when it fails
// (from either end), on random segments among random boxes and on adversarial ones: endpoints on
// voxel faces, edges and corners, axis-aligned segments lying in voxel face planes, and
// segments along the bounds. It must also be useful: decide most clear segments near
// obstacles that the block certificate cannot, and most blocked ones.
TEST(SphereClearance, VoxelVerdictsAgreeWithTheTrace) {
  const core::Aabb area{{0, 0, 0}, {6, 5, 3}};
  const DistanceField f = randomBoxesField(11, area);
  std::mt19937 rng(11);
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
  int certified = 0, near_clear = 0, near_certified = 0, blocked = 0, random_blocked = 0,
      random_decided = 0;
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
    const SphereClearance::Verdict verdict = sc.voxelsVerdict(a, b);
    if (verdict == SphereClearance::Verdict::kClear) {
      ++certified;
      EXPECT_TRUE(f.traceClear(a, b, radius)) << a.transpose() << " -> " << b.transpose();
      EXPECT_TRUE(f.segmentClear(a, b, radius));
    }
    if (verdict == SphereClearance::Verdict::kBlocked) {
      ++blocked;
      // From either end: the trace cannot step past the blocking voxel.
      EXPECT_FALSE(f.traceClear(a, b, radius)) << a.transpose() << " -> " << b.transpose();
      EXPECT_FALSE(f.traceClear(b, a, radius)) << b.transpose() << " -> " << a.transpose();
    }
    if (what == 0 && traced && !f.blocksClear(a, b, radius)) {
      ++near_clear;
      near_certified += verdict == SphereClearance::Verdict::kClear ? 1 : 0;
    }
    if (what == 0 && !f.traceClear(a, b, radius)) {
      ++random_blocked;
      random_decided += verdict == SphereClearance::Verdict::kBlocked ? 1 : 0;
    }
  }
  EXPECT_GT(blocked, 1000);
  // Half the random blocked segments (1424 of 2645 when written; the rest only graze an
  // obstacle's clearance, or end within a voxel of one or of the bounds, small radii first).
  EXPECT_GT(random_decided, random_blocked / 2) << random_decided << " of " << random_blocked;
  EXPECT_GT(certified, 1000);
  EXPECT_GT(near_clear, 200);
  // Most of the random clear segments that blocks cannot decide.
  EXPECT_GT(near_certified, near_clear * 2 / 3) << near_certified << " of " << near_clear;
  // Exact voxel edges and the bounds are refused ("unknown"), never certified.
  const SphereClearance thin(f, 0.01);
  EXPECT_FALSE(
      thin.voxelsClear({onLattice(10), onLattice(10), 2.0}, {onLattice(40), onLattice(10), 2.0}));
  EXPECT_FALSE(thin.voxelsClear({1.0, 1.0, 3.0}, {2.0, 1.0, 3.0}));
}

}  // namespace
}  // namespace morphnav::mapping
