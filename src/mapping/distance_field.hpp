#pragma once
// Euclidean signed-free distance field (ESDF) for 3D clearance queries and swept-sphere segment
// checks (MM-PRM air edges, flight). A dense grid over the map bounds, built with the exact
// separable EDT of Felzenszwalb & Huttenlocher (three 1D passes).
//
// Why our own rather than Debian's dynamicEDT3D (both measured in bench/mapping on the
// cast_arena OctoMap at 0.05 m, see src/mapping/README.md): the dense EDT builds in ~46 ms CPU
// versus ~1.3 s for DynamicEDTOctomap (max distance 2 m), gives identical voxel distances, and
// answers a query with one array read (~6 ns versus ~11 ns). dynamicEDT3D's strength,
// incremental updates, matters less while a full rebuild costs tens of milliseconds.

#include <cstdint>
#include <limits>
#include <vector>

#include "core/geometry.hpp"
#include "core/huge_page_allocator.hpp"
#include "mapping/occupancy_map.hpp"
#include "world/world.hpp"

namespace morphnav::mapping {

class DistanceField {
 public:
  DistanceField() = default;
  /// Occupied voxels of `map` inside `bounds` plus one voxel of padding (voxel-aligned grid of
  /// the map's resolution).
  /// Unknown voxels count as free when map.unknownIsFree(), else as occupied when
  /// `unknown_is_occupied` (safe flight through unexplored space is not assumed).
  /// `resolution` > 0 selects a coarser grid (a voxel is occupied when any occupied leaf
  /// overlaps it, so clearance stays conservative); 0 = the map's resolution.
  /// `max_distance` (m, > 0) truncates the stored distances at that value (still lower
  /// bounds); a finite one makes update() possible, since a voxel's value then depends only on
  /// the sources within max_distance of it.
  static DistanceField fromMap(const OccupancyMap& map, const core::Aabb& bounds,
                               bool unknown_is_occupied = false, double resolution = 0.0,
                               double max_distance = std::numeric_limits<double>::infinity());
  /// Recomputes what a change of `map` inside `changed` can affect: the voxels within
  /// max_distance of it, from the sources within 2 max_distance (exact: equals fromMap() on the
  /// same map with the same arguments, voxel for voxel). Falls back to a full rebuild when the
  /// window would be larger. Throws std::logic_error without a finite max_distance.
  void update(const OccupancyMap& map, const core::Aabb& changed);
  double maxDistance() const { return max_distance_; }
  bool unknownIsOccupied() const { return unknown_is_occupied_; }

  double resolution() const { return resolution_; }
  const core::Aabb& bounds() const { return bounds_; }
  int sizeX() const { return nx_; }
  int sizeY() const { return ny_; }
  int sizeZ() const { return nz_; }

  /// Lower bound of the distance from p to the occupied voxel volume (0 inside or touching;
  /// 0 outside the bounds, which are treated as walls). Conservative by at most sqrt(3)*res.
  /// Infinite when nothing is occupied.
  double distance(const core::Vec3& p) const;
  /// Distance between p's voxel centre and the nearest occupied voxel centre (the raw EDT).
  double voxelDistance(const core::Vec3& p) const;
  /// The radius of a ball around p inside which distance() >= `radius` at every point, so
  /// that every sample of a sphere trace there passes: voxelDistance(p) - radius - 1.5 sqrt(3)
  /// res - |p - c|, c the centre of p's voxel (the EDT is 1-Lipschitz between voxel centres,
  /// and a point lies within sqrt(3)/2 res of its voxel's centre). Never smaller than
  /// distance(p) - radius - sqrt(3) res, the bound through distance() alone; negative where
  /// there is no such ball, -1 outside the bounds.
  double clearBall(const core::Vec3& p, double radius) const;
  /// True when a sphere of `radius` swept from a to b stays clear of every occupied voxel
  /// (sphere tracing on distance(); steps of at least res/4). Cost: a segment through open
  /// space is usually decided by blocksClear() in ~10 reads of a small cached array; only
  /// segments that pass near obstacles are traced (about one field read per step, and steps
  /// shrink to res/4 where the clearance is close to `radius`).
  bool segmentClear(const core::Vec3& a, const core::Vec3& b, double radius) const;
  /// The sphere trace of segmentClear() alone. segmentClear = blocksClear || traceClear, and
  /// blocksClear implies that the trace passes, so both give the same answer (as do the
  /// certificates of SphereClearance).
  bool traceClear(const core::Vec3& a, const core::Vec3& b, double radius) const;
  /// Sufficient condition for segmentClear(): every 4×4×4-voxel block the segment crosses
  /// (exact block traversal) has all its voxel distances at least radius + sqrt(3) res, so
  /// distance() is at least `radius` at every point of the segment. False means "unknown".
  bool blocksClear(const core::Vec3& a, const core::Vec3& b, double radius) const;

 private:
  friend class SphereClearance;
  bool cellOf(const core::Vec3& p, int& i, int& j, int& k) const;
  // Distances of the voxel box [lo, hi] (inclusive) written into dist_, from the sources in
  // [slo, shi] (which contains it); the full build is the case box = source box = grid.
  void computeWindow(const OccupancyMap& map, const int lo[3], const int hi[3], const int slo[3],
                     const int shi[3]);
  void updateBlocks(const int lo[3], const int hi[3]);
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
  }

  double resolution_ = 0.05;
  double max_distance_ = std::numeric_limits<double>::infinity();
  bool unknown_is_occupied_ = false;  // as requested (applies when the map's unknown is not free)
  core::Aabb bounds_;
  core::Vec3 origin_ = core::Vec3::Zero();  // corner of voxel (0, 0, 0)
  int nx_ = 0, ny_ = 0, nz_ = 0;
  core::LargeVector<float> dist_;  // metres, voxel centre to nearest occupied voxel centre
  // Minimum of dist_ over each kBlock^3 block: segments through open space are certified
  // block by block instead of traced (the block grid is 1/64 of the field, so it stays cached).
  static constexpr int kBlock = 4;
  int bx_ = 0, by_ = 0, bz_ = 0;
  std::vector<float> block_min_;
};

}  // namespace morphnav::mapping
