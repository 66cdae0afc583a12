#include "mapping/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "mapping/edt.hpp"

namespace morphnav::mapping {

DistanceField DistanceField::fromMap(const OccupancyMap& map, const core::Aabb& bounds,
                                     bool unknown_is_occupied, double resolution,
                                     double max_distance) {
  if (!(max_distance > 0.0)) throw std::invalid_argument("DistanceField: max_distance must be > 0");
  DistanceField f;
  const double res = resolution > 0.0 ? resolution : map.resolution();
  f.resolution_ = res;
  f.max_distance_ = max_distance;
  f.unknown_is_occupied_ = unknown_is_occupied;
  f.bounds_ = bounds;
  // One voxel of padding so that layers just outside the bounds (the ground layer below z_min)
  // are sources.
  f.origin_ = (bounds.min / res).array().floor().matrix() * res - core::Vec3::Constant(res);
  const core::Vec3 n =
      ((bounds.max - f.origin_) / res).array().ceil().matrix() + core::Vec3::Ones();
  f.nx_ = std::max(1, int(n.x()));
  f.ny_ = std::max(1, int(n.y()));
  f.nz_ = std::max(1, int(n.z()));
  const std::size_t total = std::size_t(f.nx_) * f.ny_ * f.nz_;
  if (total > 400'000'000u) throw std::invalid_argument("DistanceField: grid too large");
  f.dist_.assign(total, 0.0f);
  f.bx_ = (f.nx_ + kBlock - 1) / kBlock;
  f.by_ = (f.ny_ + kBlock - 1) / kBlock;
  f.bz_ = (f.nz_ + kBlock - 1) / kBlock;
  f.block_min_.assign(std::size_t(f.bx_) * f.by_ * f.bz_, edt::kInf);
  const int lo[3] = {0, 0, 0}, hi[3] = {f.nx_ - 1, f.ny_ - 1, f.nz_ - 1};
  f.computeWindow(map, lo, hi, lo, hi);
  f.updateBlocks(lo, hi);
  return f;
}

void DistanceField::computeWindow(const OccupancyMap& map, const int lo[3], const int hi[3],
                                  const int slo[3], const int shi[3]) {
  const double res = resolution_;
  const int sx = shi[0] - slo[0] + 1, sy = shi[1] - slo[1] + 1, sz = shi[2] - slo[2] + 1;
  const std::size_t count = std::size_t(sx) * sy * sz;
  const bool full = count == dist_.size();
  const bool unknown_blocks = unknown_is_occupied_ && !map.unknownIsFree();
  const float init = unknown_blocks ? 0.0f : edt::kInf;
  // The whole grid is transformed in place; a window in a scratch grid of the source box.
  std::vector<float> scratch;
  float* g = dist_.data();
  if (full) {
    std::fill(dist_.begin(), dist_.end(), init);
  } else {
    scratch.assign(count, init);
    g = scratch.data();
  }
  const auto at = [&](int i, int j, int k) { return (std::size_t(k) * sy + j) * sx + i; };
  const auto& tree = map.tree();
  const octomap::point3d blo(float(origin_.x() + slo[0] * res + 1e-4),
                             float(origin_.y() + slo[1] * res + 1e-4),
                             float(origin_.z() + slo[2] * res + 1e-4));
  const octomap::point3d bhi(float(origin_.x() + (shi[0] + 1) * res - 1e-4),
                             float(origin_.y() + (shi[1] + 1) * res - 1e-4),
                             float(origin_.z() + (shi[2] + 1) * res - 1e-4));
  for (auto it = tree.begin_leafs_bbx(blo, bhi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const bool occ = tree.isNodeOccupied(*it);
    if (!occ && !unknown_blocks) continue;
    const double h = 0.5 * it.getSize();
    const core::Vec3 c(it.getX(), it.getY(), it.getZ());
    int r0[3], r1[3];
    for (int a = 0; a < 3; ++a) {
      r0[a] = std::max(slo[a], int(std::ceil((c[a] - h - origin_[a]) / res - 0.5 - 1e-6)));
      r1[a] = std::min(shi[a], int(std::ceil((c[a] + h - origin_[a]) / res - 0.5 - 1e-6)) - 1);
    }
    const float v = occ ? 0.0f : edt::kInf;
    for (int k = r0[2]; k <= r1[2]; ++k) {
      for (int j = r0[1]; j <= r1[1]; ++j) {
        for (int i = r0[0]; i <= r1[0]; ++i)
          g[at(i - slo[0], j - slo[1], k - slo[2])] = v;
      }
    }
  }
  // Separable passes; later passes only run on the lines the output window reads.
  const int wx0 = lo[0] - slo[0], wx1 = hi[0] - slo[0];
  const int wy0 = lo[1] - slo[1], wy1 = hi[1] - slo[1];
  edt::Scratch s(std::size_t(std::max({sx, sy, sz})));
  for (int k = 0; k < sz; ++k) {
    for (int j = 0; j < sy; ++j)
      edt::pass1d(g + at(0, j, k), sx, 1, s);
  }
  for (int k = 0; k < sz; ++k) {
    for (int i = wx0; i <= wx1; ++i)
      edt::pass1d(g + at(i, 0, k), sy, sx, s);
  }
  const std::ptrdiff_t zstride = std::ptrdiff_t(sx) * sy;
  for (int j = wy0; j <= wy1; ++j) {
    for (int i = wx0; i <= wx1; ++i)
      edt::pass1d(g + at(i, j, 0), sz, zstride, s);
  }
  const float resf = float(res), maxd = float(max_distance_);
  for (int k = lo[2]; k <= hi[2]; ++k) {
    for (int j = lo[1]; j <= hi[1]; ++j) {
      for (int i = lo[0]; i <= hi[0]; ++i) {
        float d = g[at(i - slo[0], j - slo[1], k - slo[2])];
        if (d != edt::kInf) d = std::sqrt(d) * resf;
        dist_[index(i, j, k)] = std::min(d, maxd);
      }
    }
  }
}

void DistanceField::updateBlocks(const int lo[3], const int hi[3]) {
  for (int bk = lo[2] / kBlock; bk <= hi[2] / kBlock; ++bk) {
    for (int bj = lo[1] / kBlock; bj <= hi[1] / kBlock; ++bj) {
      for (int bi = lo[0] / kBlock; bi <= hi[0] / kBlock; ++bi) {
        float m = edt::kInf;
        for (int k = bk * kBlock; k < std::min(nz_, (bk + 1) * kBlock); ++k) {
          for (int j = bj * kBlock; j < std::min(ny_, (bj + 1) * kBlock); ++j) {
            const float* d = &dist_[index(0, j, k)];
            for (int i = bi * kBlock; i < std::min(nx_, (bi + 1) * kBlock); ++i)
              m = std::min(m, d[i]);
          }
        }
        block_min_[(std::size_t(bk) * by_ + bj) * bx_ + bi] = m;
      }
    }
  }
}

void DistanceField::update(const OccupancyMap& map, const core::Aabb& changed) {
  if (!std::isfinite(max_distance_)) {
    throw std::logic_error("DistanceField::update: built without a finite max_distance");
  }
  if (dist_.empty()) return;
  const double res = resolution_;
  const int pad = int(std::ceil(max_distance_ / res)) + 1;
  const int dims[3] = {nx_, ny_, nz_};
  int lo[3], hi[3], slo[3], shi[3];
  std::size_t src = 1;
  for (int a = 0; a < 3; ++a) {
    const double a0 = (changed.min[a] - origin_[a]) / res, a1 = (changed.max[a] - origin_[a]) / res;
    if (!(a0 <= a1)) return;  // empty or NaN box: nothing changed
    const double l = std::floor(a0) - pad, h = std::floor(a1) + pad;
    if (l > dims[a] - 1 || h < 0) return;  // too far from the grid to affect it
    lo[a] = int(std::max(0.0, l));
    hi[a] = int(std::min(double(dims[a] - 1), h));
    slo[a] = std::max(0, lo[a] - pad);
    shi[a] = std::min(dims[a] - 1, hi[a] + pad);
    src *= std::size_t(shi[a] - slo[a] + 1);
  }
  if (src >= dist_.size()) {  // the window is the grid: one in-place build
    const int zero[3] = {0, 0, 0}, all[3] = {nx_ - 1, ny_ - 1, nz_ - 1};
    computeWindow(map, zero, all, zero, all);
    updateBlocks(zero, all);
    return;
  }
  computeWindow(map, lo, hi, slo, shi);
  updateBlocks(lo, hi);
}

bool DistanceField::cellOf(const core::Vec3& p, int& i, int& j, int& k) const {
  if (!bounds_.contains(p)) return false;
  i = std::min(nx_ - 1, int((p.x() - origin_.x()) / resolution_));
  j = std::min(ny_ - 1, int((p.y() - origin_.y()) / resolution_));
  k = std::min(nz_ - 1, int((p.z() - origin_.z()) / resolution_));
  return i >= 0 && j >= 0 && k >= 0;
}

double DistanceField::voxelDistance(const core::Vec3& p) const {
  int i, j, k;
  if (dist_.empty() || !cellOf(p, i, j, k)) return 0.0;
  return dist_[index(i, j, k)];
}

double DistanceField::clearBall(const core::Vec3& p, double radius) const {
  int i, j, k;
  if (dist_.empty() || !cellOf(p, i, j, k)) return -1.0;
  // q within the ball: EDT(c_q) >= EDT(c) - |c_q - c| >= EDT(c) - |q - p| - |p - c| - sqrt(3)/2
  // res, and distance(q) = EDT(c_q) - sqrt(3) res >= radius.
  const core::Vec3 centre =
      origin_ + (core::Vec3(i, j, k) + core::Vec3::Constant(0.5)) * resolution_;
  return dist_[index(i, j, k)] - radius - 1.5 * std::sqrt(3.0) * resolution_ - (p - centre).norm();
}

double DistanceField::distance(const core::Vec3& p) const {
  const double d = voxelDistance(p);
  return std::max(0.0, d - std::sqrt(3.0) * resolution_);
}

bool DistanceField::blocksClear(const core::Vec3& a, const core::Vec3& b, double radius) const {
  if (block_min_.empty() || !bounds_.contains(a) || !bounds_.contains(b)) return false;
  const double need = radius + std::sqrt(3.0) * resolution_;
  // Block coordinates as cellOf() computes voxel ones (u = (p - origin) / res), divided by the
  // block size, which is exact in binary floating point: floor(u / 4) = floor(u) / 4.
  const core::Vec3 ua = (a - origin_) / resolution_ / kBlock;
  const core::Vec3 ub = (b - origin_) / resolution_ / kBlock;
  const int nb[3] = {bx_, by_, bz_};
  int c[3], last[3], step[3];
  double t_max[3], t_delta[3];
  for (int d = 0; d < 3; ++d) {
    c[d] = std::clamp(int(std::floor(ua[d])), 0, nb[d] - 1);
    last[d] = std::clamp(int(std::floor(ub[d])), 0, nb[d] - 1);
    const double dir = ub[d] - ua[d];
    if (dir > 0.0) {
      step[d] = 1;
      t_delta[d] = 1.0 / dir;
      t_max[d] = (std::floor(ua[d]) + 1.0 - ua[d]) * t_delta[d];
    } else if (dir < 0.0) {
      step[d] = -1;
      t_delta[d] = -1.0 / dir;
      t_max[d] = (ua[d] - std::floor(ua[d])) * t_delta[d];
    } else {
      step[d] = 0;
      t_delta[d] = t_max[d] = std::numeric_limits<double>::infinity();
    }
  }
  // Amanatides-Woo traversal; at most one block per axis crossing, so it always terminates.
  for (int guard = bx_ + by_ + bz_ + 3; guard > 0; --guard) {
    if (block_min_[(std::size_t(c[2]) * by_ + c[1]) * bx_ + c[0]] < need) return false;
    if (c[0] == last[0] && c[1] == last[1] && c[2] == last[2]) return true;
    const int ax =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[ax] > 1.0) return true;
    c[ax] += step[ax];
    if (c[ax] < 0 || c[ax] >= nb[ax]) return false;
    t_max[ax] += t_delta[ax];
  }
  return false;
}

bool DistanceField::segmentClear(const core::Vec3& a, const core::Vec3& b, double radius) const {
  return blocksClear(a, b, radius) || traceClear(a, b, radius);
}

bool DistanceField::traceClear(const core::Vec3& a, const core::Vec3& b, double radius) const {
  const core::Vec3 ab = b - a;
  const double len = ab.norm();
  const core::Vec3 dir = len > 0.0 ? core::Vec3(ab / len) : core::Vec3::Zero();
  const double min_step = 0.25 * resolution_;
  double t = 0.0;
  while (true) {
    const double d = distance(a + t * dir);
    if (d < radius) return false;
    if (t >= len) return true;
    // Every point within d - radius of here is at least `radius` from the obstacles.
    t = std::min(len, t + std::max(d - radius, min_step));
  }
}

}  // namespace morphnav::mapping
