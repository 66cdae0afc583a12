#include "mapping/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "mapping/edt.hpp"

namespace morphnav::mapping {

DistanceField DistanceField::fromMap(const OccupancyMap& map, const core::Aabb& bounds,
                                     bool unknown_is_occupied, double resolution) {
  DistanceField f;
  const double res = resolution > 0.0 ? resolution : map.resolution();
  f.resolution_ = res;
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
  const bool unknown_blocks = unknown_is_occupied && !map.unknownIsFree();
  f.dist_.assign(total, unknown_blocks ? 0.0f : edt::kInf);
  const auto& tree = map.tree();
  const octomap::point3d lo(float(f.origin_.x() + 1e-4), float(f.origin_.y() + 1e-4),
                            float(f.origin_.z() + 1e-4));
  const octomap::point3d hi(float(f.origin_.x() + f.nx_ * res - 1e-4),
                            float(f.origin_.y() + f.ny_ * res - 1e-4),
                            float(f.origin_.z() + f.nz_ * res - 1e-4));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const bool occ = tree.isNodeOccupied(*it);
    if (!occ && !unknown_blocks) continue;
    const double h = 0.5 * it.getSize();
    const core::Vec3 c(it.getX(), it.getY(), it.getZ());
    int r0[3], r1[3];
    const int dims[3] = {f.nx_, f.ny_, f.nz_};
    for (int a = 0; a < 3; ++a) {
      r0[a] = std::max(0, int(std::ceil((c[a] - h - f.origin_[a]) / res - 0.5 - 1e-6)));
      r1[a] =
          std::min(dims[a] - 1, int(std::ceil((c[a] + h - f.origin_[a]) / res - 0.5 - 1e-6)) - 1);
    }
    const float v = occ ? 0.0f : edt::kInf;
    for (int k = r0[2]; k <= r1[2]; ++k) {
      for (int j = r0[1]; j <= r1[1]; ++j) {
        for (int i = r0[0]; i <= r1[0]; ++i)
          f.dist_[f.index(i, j, k)] = v;
      }
    }
  }
  edt::Scratch s(std::size_t(std::max({f.nx_, f.ny_, f.nz_})));
  const std::ptrdiff_t sx = 1, sy = f.nx_, sz = std::ptrdiff_t(f.nx_) * f.ny_;
  for (int k = 0; k < f.nz_; ++k) {
    for (int j = 0; j < f.ny_; ++j)
      edt::pass1d(&f.dist_[f.index(0, j, k)], f.nx_, sx, s);
  }
  for (int k = 0; k < f.nz_; ++k) {
    for (int i = 0; i < f.nx_; ++i)
      edt::pass1d(&f.dist_[f.index(i, 0, k)], f.ny_, sy, s);
  }
  for (int j = 0; j < f.ny_; ++j) {
    for (int i = 0; i < f.nx_; ++i)
      edt::pass1d(&f.dist_[f.index(i, j, 0)], f.nz_, sz, s);
  }
  const float resf = float(res);
  for (float& d : f.dist_) {
    if (d != edt::kInf) d = std::sqrt(d) * resf;
  }
  f.bx_ = (f.nx_ + kBlock - 1) / kBlock;
  f.by_ = (f.ny_ + kBlock - 1) / kBlock;
  f.bz_ = (f.nz_ + kBlock - 1) / kBlock;
  f.block_min_.assign(std::size_t(f.bx_) * f.by_ * f.bz_, edt::kInf);
  for (int k = 0; k < f.nz_; ++k) {
    for (int j = 0; j < f.ny_; ++j) {
      float* row = &f.block_min_[(std::size_t(k / kBlock) * f.by_ + j / kBlock) * f.bx_];
      const float* d = &f.dist_[f.index(0, j, k)];
      for (int i = 0; i < f.nx_; ++i)
        row[i / kBlock] = std::min(row[i / kBlock], d[i]);
    }
  }
  return f;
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
