#pragma once
// Drivable surfaces: connected horizontal regions of the costmap where the UGV may stand (the
// ground plane, platform tops). The MM-PRM samples its ground nodes here.
//
// A surface is a 4-connected component of cells with cost below 253 (free of the inscribed
// footprint, known) whose neighbours' elevations differ by at most max_step, kept when it is
// wide enough for the UGV: some cell lies at least min_clearance (default: the UGV's
// circumscribed radius, so it can turn in place) from every lethal cell.

#include <cstdint>
#include <random>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/costmap_2d.hpp"
#include "mapping/costmap_builder.hpp"

namespace morphnav::mapping {

struct DrivableSurface {
  int id = 0;                ///< index in DrivableSurfaces::surfaces()
  double height = 0.0;       ///< median elevation of its cells, m
  std::vector<int> cells;    ///< costmap cell indices (my * size_x + mx), cost < 253
  double area_m2 = 0.0;      ///< cells.size() * resolution^2
  double max_clearance = 0;  ///< largest distance of a cell to a lethal cell, m
  core::Vec2 min_xy = core::Vec2::Zero(), max_xy = core::Vec2::Zero();  ///< cell-centre bounds
};

class DrivableSurfaces {
 public:
  DrivableSurfaces() = default;
  /// `obstacle_distance`: CostmapBuilder::obstacleDistance() of the same costmap.
  DrivableSurfaces(const Costmap2D& costmap, const std::vector<float>& obstacle_distance,
                   double min_clearance, double max_step);
  /// From a built costmap; min_clearance < 0 selects 2 x the inscribed radius (for the M4
  /// UGV 0.35 m, close to its circumscribed radius 0.39 m). Planners pass
  /// profile.ugv.circumscribedRadius() to require room to turn in place.
  static DrivableSurfaces extract(const CostmapBuilder& builder, double min_clearance);

  /// Sorted by area, largest first (normally the ground plane).
  const std::vector<DrivableSurface>& surfaces() const { return surfaces_; }
  /// Surface id under (x, y), -1 when the cell belongs to none.
  int surfaceAt(double x, double y) const;
  /// Uniform random point (x, y, surface height at that cell) on a surface's cells.
  core::Vec3 sample(int surface, std::mt19937_64& rng) const;
  /// Uniform over the union of all surfaces (area-weighted); returns the surface id in `id`.
  core::Vec3 sampleAny(std::mt19937_64& rng, int* id = nullptr) const;
  double totalArea() const;

 private:
  core::Vec3 pointIn(int cell, std::mt19937_64& rng) const;

  std::vector<DrivableSurface> surfaces_;
  std::vector<int> label_;  // per cell: surface id or -1
  std::vector<float> elevation_;
  int size_x_ = 0, size_y_ = 0;
  double resolution_ = 0.05;
  core::Vec2 origin_ = core::Vec2::Zero();
};

}  // namespace morphnav::mapping
