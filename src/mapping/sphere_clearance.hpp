#pragma once
// Certificates for a sphere of one fixed radius, precomputed from a DistanceField: which
// voxels clear it and which block it (two bitmaps in 4×4×4 bricks, one 64-bit word per block
// of the field each) and which blocks clear (a summed-volume table over the block grid). They
// decide a segment or a box from a few cached reads where DistanceField::segmentClear traces
// through the full field (a read per step, each waiting for the last); where they cannot, the
// caller traces. Each "clear" implies the trace passes and each "blocked" that it fails, so
// answers never change.
//
// Memory and build: each bitmap is 1/32 of the field's bytes (440 KB for cast_arena's 10 × 10
// × 4 m at 5 cm), the table 1/128. Built in one pass, reading voxels only in blocks near
// obstacles: 2 ms for cast_arena, 9 ms for warehouse (53 MB field), as measured by
// `morphnav bench mmprm` (sphere_clearance_build_ms) on this 2-core VM.

#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/distance_field.hpp"

namespace morphnav::mapping {

class SphereClearance {
 public:
  SphereClearance(const DistanceField& field, double radius);

  double radius() const { return radius_; }

  /// What the voxel traversal of a segment says about DistanceField::traceClear(a, b, radius)
  /// (from either end).
  enum class Verdict : std::uint8_t {
    kClear,    ///< every voxel crossed has distance >= radius + sqrt(3) res: every sample passes
    kBlocked,  ///< a voxel crossed is so close to an obstacle that the trace cannot step past it
    kUnknown,  ///< neither: the caller traces
  };

  /// Exact voxel traversal of the segment a-b. kClear when every voxel crossed clears (see
  /// Verdict). kBlocked when one voxel crossed has voxel distance < radius - res / 4 (and
  /// radius > (1/4 + sqrt(3)) res): distance() there is below radius - (1/4 + sqrt(3)) res,
  /// and since distance() falls by at most a step + sqrt(3) res between two points, a trace
  /// step (at most max(distance() - radius, res / 4) long) from a passing sample cannot get
  /// past such a point, so the trace stops at or before it. kUnknown otherwise, and where the
  /// segment passes within 1e-6 voxels of a voxel edge or corner, or ends within 1 µm of the
  /// field's bounds: a rounded sample could fall outside the traversed voxels there. Cost:
  /// one bit test per voxel crossed, and one more in the blocking bitmap per voxel that does
  /// not clear (until the first that blocks). Segments that only graze an obstacle's
  /// clearance stay kUnknown: in the MM-PRM builder about 85 % of the blocked pairs, which it
  /// then traces. The builder runs it only on the part of a segment its end certificates
  /// leave open.
  Verdict voxelsVerdict(const core::Vec3& a, const core::Vec3& b) const;
  /// voxelsVerdict(a, b) == kClear.
  bool voxelsClear(const core::Vec3& a, const core::Vec3& b) const {
    return voxelsVerdict(a, b) == Verdict::kClear;
  }

  /// An axis-aligned box around p made of whole blocks whose voxels all clear (as above),
  /// grown greedily face by face (the box inflation of safe-flight-corridor planners, Liu et
  /// al. 2017, on the block grid), up to the blocks that contain p ± `reach` (so at most
  /// reach + one block from p), clipped to the field's bounds and shrunk by 1 µm.
  /// DistanceField::distance() >= radius everywhere inside it, so a segment with both ends inside
  /// is clear. Empty (min > max) when p's own block does not clear. Near a wall the box stretches
  /// along the wall, where balls of clearance around points stay small. Cost: an O(1) emptiness
  /// test (8 table reads) per face step, at most 6 reach / block size steps.
  core::Aabb box(const core::Vec3& p, double reach) const;

 private:
  // Voxel (i, j, k)'s bit in a bitmap of bricks (one word per block).
  bool bitOf(const std::vector<std::uint64_t>& bits, int i, int j, int k) const {
    const std::uint64_t word = bits[(std::size_t(k >> 2) * by_ + (j >> 2)) * bx_ + (i >> 2)];
    return (word >> ((i & 3) | (j & 3) << 2 | (k & 3) << 4)) & 1u;
  }
  bool voxelClear(int i, int j, int k) const { return bitOf(bricks_, i, j, k); }
  // Whether a block in [i0, i1) x [j0, j1) x [k0, k1) does not clear.
  bool anyBlockedIn(int i0, int j0, int k0, int i1, int j1, int k1) const;
  std::uint16_t sum(int i, int j, int k) const {
    return sums_[(std::size_t(k) * (by_ + 1) + j) * (bx_ + 1) + i];
  }

  bool voxelBlocks(int i, int j, int k) const { return bitOf(blocking_, i, j, k); }

  const DistanceField* field_;
  double radius_;
  double blocks_below_ = -1.0;  // a voxel whose field value is below this blocks; -1: none
  int bx_ = 0, by_ = 0, bz_ = 0;
  double block_size_ = 0.0;
  std::vector<std::uint64_t> bricks_;
  // Voxels that block (field value < blocks_below_), in the same bricks: a field read for
  // every non-clearing voxel a traversal met went to DRAM (the field does not stay cached).
  std::vector<std::uint64_t> blocking_;
  // Summed-volume table of the blocks that do not clear, modulo 2^16: half the bytes of
  // 32-bit counts (450 KB instead of 900 KB for warehouse, fewer cache misses per box), exact
  // for any box of fewer than 65536 blocks (anyBlockedIn splits larger ones).
  std::vector<std::uint16_t> sums_;
};

}  // namespace morphnav::mapping
