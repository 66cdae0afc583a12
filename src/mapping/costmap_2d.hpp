#pragma once
// 2.5D costmap on the driving plane, with costmap_2d (ROS) cost semantics:
//   0 free ... 252 decaying inflation, 253 inscribed (robot centre here => footprint touches an
//   obstacle), 254 lethal (an obstacle cell), 255 unknown.
// Each cell also stores the elevation of the drivable surface it lies on (NaN: none), so a
// platform top is a separate drivable surface at its own height.

#include <cstdint>
#include <limits>
#include <vector>

#include "core/geometry.hpp"

namespace morphnav::mapping {

inline constexpr std::uint8_t kFreeSpace = 0;
inline constexpr std::uint8_t kInscribedInflatedObstacle = 253;
inline constexpr std::uint8_t kLethalObstacle = 254;
inline constexpr std::uint8_t kNoInformation = 255;

class Costmap2D {
 public:
  Costmap2D() = default;
  /// `origin`: world (x, y) of the outer corner of cell (0, 0).
  Costmap2D(int size_x, int size_y, double resolution, const core::Vec2& origin,
            std::uint8_t default_cost = kFreeSpace);

  int sizeX() const { return size_x_; }
  int sizeY() const { return size_y_; }
  double resolution() const { return resolution_; }
  const core::Vec2& origin() const { return origin_; }
  std::size_t cellCount() const { return costs_.size(); }

  bool inBounds(int mx, int my) const { return mx >= 0 && my >= 0 && mx < size_x_ && my < size_y_; }
  std::size_t index(int mx, int my) const {
    return static_cast<std::size_t>(my) * static_cast<std::size_t>(size_x_) +
           static_cast<std::size_t>(mx);
  }
  std::uint8_t cost(int mx, int my) const { return costs_[index(mx, my)]; }
  void setCost(int mx, int my, std::uint8_t c) { costs_[index(mx, my)] = c; }
  const std::uint8_t* data() const { return costs_.data(); }
  std::uint8_t* data() { return costs_.data(); }

  /// Elevation (z, m) of the drivable surface at the cell; NaN when there is none.
  float elevation(int mx, int my) const { return elevation_[index(mx, my)]; }
  void setElevation(int mx, int my, float z) { elevation_[index(mx, my)] = z; }
  const float* elevationData() const { return elevation_.data(); }
  float* elevationData() { return elevation_.data(); }

  /// World -> cell; false when outside the map.
  bool worldToMap(double wx, double wy, int& mx, int& my) const;
  /// Cell centre in world coordinates.
  core::Vec2 mapToWorld(int mx, int my) const {
    return {origin_.x() + (mx + 0.5) * resolution_, origin_.y() + (my + 0.5) * resolution_};
  }
  /// Sets every cell to `c` (elevations untouched).
  void fill(std::uint8_t c);

  /// Observation layer (a live map's; empty otherwise): true where a known obstacle may go on
  /// unseen: the cell lies near one (CostmapParams::unseen_shadow), has no occupied run, no free
  /// voxel in its driving band and was never stood on. The builder raises its cost
  /// (CostmapParams::unseen_cost); a local planner that keeps the footprint off such cells
  /// reads the flag here.
  bool tracksUnseen() const { return !unseen_.empty(); }
  bool unseen(int mx, int my) const { return !unseen_.empty() && unseen_[index(mx, my)] != 0; }
  void enableUnseenLayer() { unseen_.assign(costs_.size(), 1); }
  void setUnseen(int mx, int my, bool u) { unseen_[index(mx, my)] = u ? 1 : 0; }

 private:
  int size_x_ = 0;
  int size_y_ = 0;
  double resolution_ = 0.05;
  core::Vec2 origin_ = core::Vec2::Zero();
  std::vector<std::uint8_t> costs_;
  std::vector<float> elevation_;
  std::vector<std::uint8_t> unseen_;
};

}  // namespace morphnav::mapping
