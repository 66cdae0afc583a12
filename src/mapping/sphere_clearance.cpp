#include "mapping/sphere_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace morphnav::mapping {

SphereClearance::SphereClearance(const DistanceField& field, double radius)
    : field_(&field),
      radius_(radius),
      bx_(field.bx_),
      by_(field.by_),
      bz_(field.bz_),
      block_size_(DistanceField::kBlock * field.resolution_) {
  static_assert(DistanceField::kBlock == 4, "a brick is 4 x 4 x 4 voxels, one bit each");
  // See voxelsVerdict: the 1e-6 res margin covers the rounding of the trace's sample points.
  const double res = field.resolution_;
  if (radius - (0.25 + std::sqrt(3.0)) * res > 1e-6 * res)
    blocks_below_ = radius - 0.25 * res - 1e-6 * res;
  // The trace fails where distance() = voxel distance - sqrt(3) res < radius; the 1e-9 keeps
  // that subtraction's rounding on the safe side.
  const double need = radius + std::sqrt(3.0) * field.resolution_ + 1e-9;
  const std::size_t blocks = std::size_t(bx_) * by_ * bz_;
  bricks_.assign(blocks, ~std::uint64_t{0});  // voxels past the grid's end stay set
  blocking_.assign(blocks, 0);
  // Row by row through the field (sequential reads the prefetcher can follow), reading only
  // the 4-voxel pieces of blocks that have a voxel below `need` (near obstacles).
  std::vector<int> near;  // blocks of one block row with a voxel below `need`
  for (int bk = 0; bk < bz_; ++bk) {
    for (int bj = 0; bj < by_; ++bj) {
      const std::size_t brow = (std::size_t(bk) * by_ + bj) * bx_;
      near.clear();
      for (int bi = 0; bi < bx_; ++bi) {
        if (field.block_min_[brow + bi] < need) near.push_back(bi);
      }
      if (near.empty()) continue;
      for (int k = 4 * bk; k < std::min(4 * bk + 4, field.nz_); ++k) {
        for (int j = 4 * bj; j < std::min(4 * bj + 4, field.ny_); ++j) {
          const float* row = &field.dist_[field.index(0, j, k)];
          const int shift = (j & 3) << 2 | (k & 3) << 4;
          for (const int bi : near) {
            std::uint64_t cleared = 0, blocks_here = 0;
            for (int x = 0; x < 4 && 4 * bi + x < field.nx_; ++x) {
              const float v = row[4 * bi + x];
              cleared |= std::uint64_t(v < need) << (x | shift);
              blocks_here |= std::uint64_t(v < blocks_below_) << (x | shift);
            }
            bricks_[brow + bi] &= ~cleared;
            blocking_[brow + bi] |= blocks_here;
          }
        }
      }
    }
  }
  sums_.assign(std::size_t(bx_ + 1) * (by_ + 1) * (bz_ + 1), 0);
  auto at = [&](int i, int j, int k) -> std::uint16_t& {
    return sums_[(std::size_t(k) * (by_ + 1) + j) * (bx_ + 1) + i];
  };
  for (int k = 0; k < bz_; ++k) {
    for (int j = 0; j < by_; ++j) {
      for (int i = 0; i < bx_; ++i) {
        const bool blocked = bricks_[(std::size_t(k) * by_ + j) * bx_ + i] != ~std::uint64_t{0};
        // Counts modulo 2^16 (the conversion to uint16_t wraps): see anyBlockedIn.
        at(i + 1, j + 1, k + 1) = static_cast<std::uint16_t>(
            (blocked ? 1 : 0) + at(i, j + 1, k + 1) + at(i + 1, j, k + 1) + at(i + 1, j + 1, k) -
            at(i, j, k + 1) - at(i, j + 1, k) - at(i + 1, j, k) + at(i, j, k));
      }
    }
  }
}

SphereClearance::Verdict SphereClearance::voxelsVerdict(const core::Vec3& a,
                                                        const core::Vec3& b) const {
  const DistanceField& f = *field_;
  if (f.dist_.empty()) return Verdict::kUnknown;
  // Both ends 1 µm inside the bounds: no sample of the trace can round out of them.
  constexpr double kInside = 1e-6;
  for (int d = 0; d < 3; ++d) {
    if (std::min(a[d], b[d]) < f.bounds_.min[d] + kInside ||
        std::max(a[d], b[d]) > f.bounds_.max[d] - kInside) {
      return Verdict::kUnknown;
    }
  }
  // Voxel coordinates as DistanceField::cellOf() computes them (u >= 0 inside the bounds, so
  // int() is floor()). A sample of the trace lies within ~1e-12 voxels of the segment; where
  // the segment comes within kNear of a voxel face other than the one it crosses (an edge or
  // a corner), a sample could land in a voxel the traversal skips.
  constexpr double kNear = 1e-6;
  const int n[3] = {f.nx_, f.ny_, f.nz_};
  const double inv_res = 1.0 / f.resolution_;
  int c[3], left[3], step[3];
  double t_max[3], t_delta[3], near[3];
  for (int d = 0; d < 3; ++d) {
    // Multiplied by 1 / res: within 1e-13 voxels of cellOf()'s quotient, far inside kNear.
    const double ua = (a[d] - f.origin_[d]) * inv_res;
    const double ub = (b[d] - f.origin_[d]) * inv_res;
    // u >= 0 here, so int() is floor() (std::floor is a libm call without SSE4.1).
    const int ia = int(ua), ib = int(ub);
    const double fa = ua - ia, fb = ub - ib;  // positions inside the voxel, [0, 1)
    if (fa < kNear || fa > 1.0 - kNear || fb < kNear || fb > 1.0 - kNear) return Verdict::kUnknown;
    c[d] = std::min(n[d] - 1, ia);
    left[d] = std::abs(std::min(n[d] - 1, ib) - c[d]);
    const double dir = ub - ua;
    step[d] = dir > 0.0 ? 1 : -1;
    if (dir != 0.0) {
      t_delta[d] = 1.0 / std::abs(dir);
      t_max[d] = (dir > 0.0 ? 1.0 - fa : fa) * t_delta[d];
    } else {
      t_delta[d] = t_max[d] = std::numeric_limits<double>::infinity();
    }
    near[d] = kNear * t_delta[d];
  }
  // A voxel that does not clear leaves the verdict open (kUnknown) unless it blocks; the walk
  // goes on, since a later voxel may block.
  bool open = false;
  auto visit = [&] {
    if (voxelClear(c[0], c[1], c[2])) return false;
    if (voxelBlocks(c[0], c[1], c[2])) return true;
    open = true;
    return false;
  };
  if (visit()) return Verdict::kBlocked;
  // Amanatides-Woo: step the axis whose face comes first; unknown at an edge or a corner
  // (another face within kNear) or when rounding puts the walk out of step with the end voxel.
  for (int steps = left[0] + left[1] + left[2]; steps > 0; --steps) {
    const int ax =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const int o1 = ax == 0 ? 1 : 0, o2 = ax == 2 ? 1 : 2;
    if (t_max[o1] - t_max[ax] < near[o1] || t_max[o2] - t_max[ax] < near[o2] || left[ax] == 0) {
      return Verdict::kUnknown;
    }
    --left[ax];
    t_max[ax] += t_delta[ax];
    c[ax] += step[ax];
    if (visit()) return Verdict::kBlocked;
  }
  return open ? Verdict::kUnknown : Verdict::kClear;
}

bool SphereClearance::anyBlockedIn(int i0, int j0, int k0, int i1, int j1, int k1) const {
  const int size[3] = {i1 - i0, j1 - j0, k1 - k0};
  if (std::int64_t{size[0]} * size[1] * size[2] >= 65536) {
    // The count could wrap to 0: halve the longest side.
    const int d = size[0] >= size[1] && size[0] >= size[2] ? 0 : size[1] >= size[2] ? 1 : 2;
    int first_hi[3] = {i1, j1, k1}, second_lo[3] = {i0, j0, k0};
    first_hi[d] = second_lo[d] = second_lo[d] + size[d] / 2;
    return anyBlockedIn(i0, j0, k0, first_hi[0], first_hi[1], first_hi[2]) ||
           anyBlockedIn(second_lo[0], second_lo[1], second_lo[2], i1, j1, k1);
  }
  // Exact: the true count is below 2^16, so it is its own residue.
  const auto count = static_cast<std::uint16_t>(
      sum(i1, j1, k1) - sum(i0, j1, k1) - sum(i1, j0, k1) - sum(i1, j1, k0) + sum(i0, j0, k1) +
      sum(i0, j1, k0) + sum(i1, j0, k0) - sum(i0, j0, k0));
  return count != 0;
}

core::Aabb SphereClearance::box(const core::Vec3& p, double reach) const {
  const core::Aabb empty{core::Vec3::Ones(), core::Vec3::Zero()};
  const DistanceField& f = *field_;
  if (sums_.empty() || !f.bounds_.contains(p)) return empty;
  const int nb[3] = {bx_, by_, bz_};
  int lo[3], hi[3], lim_lo[3], lim_hi[3];  // block ranges, inclusive
  for (int d = 0; d < 3; ++d) {
    const double u = (p[d] - f.origin_[d]) / block_size_;
    lo[d] = hi[d] = std::clamp(int(std::floor(u)), 0, nb[d] - 1);
    lim_lo[d] = std::clamp(int(std::floor(u - reach / block_size_)), 0, nb[d] - 1);
    lim_hi[d] = std::clamp(int(std::floor(u + reach / block_size_)), 0, nb[d] - 1);
  }
  auto clear = [&](const int* a, const int* b) {
    return !anyBlockedIn(a[0], a[1], a[2], b[0] + 1, b[1] + 1, b[2] + 1);
  };
  if (!clear(lo, hi)) return empty;
  // Round-robin over the six faces, one block layer at a time, so that the box stays as
  // round as the free space allows. A round first tests the box grown on every open face at
  // once: when that is clear, the six one-face tests would all pass too (their slabs make up
  // the same box), so one test replaces them; in open space most rounds are such rounds.
  bool open[6] = {true, true, true, true, true, true};
  for (bool grew = true; grew;) {
    grew = false;
    int all_lo[3] = {lo[0], lo[1], lo[2]}, all_hi[3] = {hi[0], hi[1], hi[2]};
    bool any = false;
    for (int face = 0; face < 6; ++face) {
      const int d = face / 2;
      const bool up = face % 2 == 1;
      if (open[face] && (up ? hi[d] >= lim_hi[d] : lo[d] <= lim_lo[d])) open[face] = false;
      if (!open[face]) continue;
      (up ? all_hi[d] : all_lo[d]) += up ? 1 : -1;
      any = true;
    }
    if (any && clear(all_lo, all_hi)) {
      std::copy(all_lo, all_lo + 3, lo);
      std::copy(all_hi, all_hi + 3, hi);
      grew = true;
      continue;
    }
    for (int face = 0; face < 6; ++face) {
      if (!open[face]) continue;
      const int d = face / 2;
      const bool up = face % 2 == 1;
      int a[3] = {lo[0], lo[1], lo[2]}, b[3] = {hi[0], hi[1], hi[2]};
      a[d] = b[d] = up ? hi[d] + 1 : lo[d] - 1;
      if (!clear(a, b)) {
        open[face] = false;
        continue;
      }
      (up ? hi[d] : lo[d]) += up ? 1 : -1;
      grew = true;
    }
  }
  constexpr double kMargin = 1e-6;
  core::Aabb box;
  for (int d = 0; d < 3; ++d) {
    box.min[d] = std::max(f.origin_[d] + lo[d] * block_size_, f.bounds_.min[d]) + kMargin;
    box.max[d] = std::min(f.origin_[d] + (hi[d] + 1) * block_size_, f.bounds_.max[d]) - kMargin;
  }
  return box;
}

}  // namespace morphnav::mapping
