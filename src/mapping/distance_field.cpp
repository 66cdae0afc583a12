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

double DistanceField::distance(const core::Vec3& p) const {
  const double d = voxelDistance(p);
  return std::max(0.0, d - std::sqrt(3.0) * resolution_);
}

bool DistanceField::segmentClear(const core::Vec3& a, const core::Vec3& b, double radius) const {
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
