#pragma once
// The 2.5D costmap of the paper's ground navigation: occupied voxels of the 3D map whose height
// above the local ground lies in a band are projected onto the driving plane and inflated with
// costmap_2d semantics from the UGV footprint.
//
// Per column of cells the occupied voxels form runs. The local ground (the cell's elevation)
// is the top of the lowest *thin* run (at most floor_thickness thick: the ground layer, a
// platform top seen from above). A thick run from below the ground up (an obstacle, a
// platform's side) makes the cell lethal. A cell is also lethal when a voxel lies in
// (elevation + band_min, elevation + band_max], or when a 4-neighbour's elevation differs by
// more than max_step (a drop-off edge or the foot of a wall). Cells without any run are unknown
// (255), or free at the world ground height when the map says unknown space is free.

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <octomap/octomap_types.h>

#include "core/geometry.hpp"
#include "mapping/costmap_2d.hpp"
#include "mapping/occupancy_map.hpp"
#include "robot/robot_profile.hpp"
#include "world/scenario.hpp"

namespace morphnav::mapping {

struct CostmapParams {
  double resolution = 0.05;
  double band_min = 0.05;         ///< m above the local ground
  double band_max = 0.45;         ///< m above the local ground (UGV height + margin)
  double floor_thickness = 0.10;  ///< thickest run that still counts as a floor, m
  double max_step = 0.06;         ///< largest elevation change the wheels drive over, m
  double inscribed_radius = 0.175;
  double inflation_radius = 0.55;
  double cost_scaling = 3.0;  ///< k in 252 exp(-k (d - inscribed_radius))
  /// Cost of a cell without any occupied run when the map does not say unknown is free
  /// (Nav2's track_unknown_space). 255: stays unknown, elevation NaN (a planner's
  /// allow_unknown decides). 0..252: drivable at this cost, assumed at the ground height (its
  /// elevation, so the step rule and the drivable surfaces apply to it; inflation may raise it).
  /// 253 and 254 are rejected.
  std::uint8_t unknown_cost = kNoInformation;
  /// Unknown cells within this distance (m) of a known obstacle cell are obstacle cells too:
  /// a wall seen end-on or from one side may go on where the camera has not looked (behind a
  /// corner, below its minimum range), and a robot turning round it would sweep into it. 0: off
  /// (the given map has no unknown). The extension does not chain: only known cells seed it.
  double unknown_obstacle_extension = 0.0;
  /// obstacleDistance() saturates here, m. Infinite: exact everywhere after build(), while
  /// update() keeps it exact only within the inflation radius of the change; finite: update()
  /// re-inflates far enough that it equals build() everywhere (the live map's setting).
  double distance_max = std::numeric_limits<double>::infinity();
  /// Keep the costmap's observation layer (Costmap2D::unseen): cells without an occupied run,
  /// within `unseen_shadow` of a known (or extension) obstacle cell, whose driving band no ray
  /// has crossed free and that were never driven over; they cost at least `unseen_cost`, and
  /// `unknown_obstacle_extension` spares cells the robot stood on. A change of free space alone
  /// then changes costs: update() must be given the box of every change, not only where
  /// occupancy changed. Costs one pass over the band's leaves of each updated window (the live
  /// map's setting; the given maps have no unknown).
  bool track_unseen = false;
  /// m, at most distance_max (cells nearer than it). Far from anything known the robot may move
  /// where it has not looked (its start, a turn in the open); near a wall it has seen, only where
  /// it has seen.
  double unseen_shadow = 1.0;
  /// Ground-planning cost of those cells (at least; 0..252): above unknown_cost, so that a
  /// path rounds a wall end it has only seen from one side wide enough for the camera to see
  /// round it, where known floor allows, and hugs it only where nothing else goes.
  std::uint8_t unseen_cost = 200;

  /// UGV footprint of the profile and the scenario's mapping block.
  static CostmapParams fromProfile(const robot::RobotProfile& profile,
                                   const world::MapSettings& settings = {});
};

/// costmap_2d's inflation cost of a cell whose centre is `distance` m from the nearest lethal
/// cell centre: 254 at 0, 253 within the inscribed radius, 252 exp(-k (d - r_in)) out to the
/// inflation radius (rounded down, as costmap_2d's unsigned char cast), 0 beyond.
std::uint8_t inflationCost(double distance, const CostmapParams& params);

class CostmapBuilder {
 public:
  /// The costmap covers the x-y extent of `area` (outer cells may reach past it).
  CostmapBuilder(const core::Aabb& area, double ground_height, const CostmapParams& params);

  /// Full projection + inflation.
  void build(const OccupancyMap& map);
  /// Recomputes only what a change of the map inside `touched` can affect: projection of the
  /// cells under it (plus one ring for the step rule) and the inflation within the inflation
  /// radius around them. Equals build() on the same map.
  void update(const OccupancyMap& map, const core::Aabb& touched);

  const Costmap2D& costmap() const { return costmap_; }
  const CostmapParams& params() const { return params_; }
  /// The ground under unknown cells (the floor the mission started on), m.
  double groundHeight() const { return ground_height_; }
  /// Distance (m) from each cell centre to the nearest lethal cell centre (inf: none known).
  const std::vector<float>& obstacleDistance() const { return distance_; }
  std::size_t lethalCells() const;
  /// False where the cell has no occupied run (unknown), whatever cost the policy gives it.
  bool cellKnown(int mx, int my) const { return raw_[costmap_.index(mx, my)] != 2; }

  /// The robot stood here: cells whose centres lie inside `footprint` at `pose`, shrunk by
  /// `shrink` m on every side (the pose's error), are observed from now on (track_unseen).
  /// Takes effect at once in costmap() (unseen flags and their costs); the wall extension
  /// spares them from the next update() over them on. True when a cell was new.
  bool markTraversed(const core::Pose2& pose, const robot::BoxSize& footprint, double shrink);

 private:
  struct Window {
    int x0, y0, x1, y1;  // inclusive cell range
  };
  Window clampWindow(int x0, int y0, int x1, int y1) const;
  Window windowOf(const core::Aabb& box, double pad) const;
  void project(const OccupancyMap& map, const Window& w);
  void scanBandFree(const OccupancyMap& map, const Window& w);
  void observe(const Window& w);
  void clearUnseenCell(int i, int j);  // markTraversed: the base cost back
  Window leafCells(double cx, double cy, double half_size, const Window& w) const;
  std::pair<octomap::point3d, octomap::point3d> bbxOf(const Window& w, double z0, double z1) const;
  std::uint8_t baseCost(std::size_t idx, double distance) const;  // projection + inflation
  void applySteps(const Window& w);
  void inflate(const Window& write);
  int padCells() const;  // cells the inflation (and the distance cap, the extension) reach
  int extensionCells() const;
  bool unknownDrivable() const { return params_.unknown_cost < kInscribedInflatedObstacle; }

  CostmapParams params_;
  double ground_height_;
  double z_min_, z_max_;
  Costmap2D costmap_;
  std::vector<std::uint8_t> raw_;  // per cell: 0 free, 1 lethal, 2 unknown (before steps)
  std::vector<std::uint8_t> lethal_;
  std::vector<std::uint8_t> suspect_;  // unknown, within unknown_obstacle_extension of lethal_
  std::vector<float> distance_;
  std::vector<std::uint8_t> traversed_;  // track_unseen: cells the robot has stood on
  std::vector<std::uint8_t> band_free_;  // track_unseen: a free voxel in the driving band
};

/// One-shot: build the costmap of `map` over `area`.
Costmap2D buildCostmap(const OccupancyMap& map, const core::Aabb& area, double ground_height,
                       const CostmapParams& params);

/// Axis-aligned bounds of a cloud and its sensor origin: what an insertion may have touched.
core::Aabb touchedRegion(const PointCloud& points, const core::Vec3& sensor_origin);

}  // namespace morphnav::mapping
