#pragma once
// The map built while the robot moves: depth frames inserted into the OctoMap at the (SLAM)
// camera pose with free-space clearing, and the 2.5D costmap, the drivable surfaces and the 3D
// distance field updated over the region that changed. The layers live in a ScenarioMaps, so a
// consumer that reads `const ScenarioMaps&` today sees the live layers in place.
//
// Unknown space (modelled on Nav2's track_unknown_space, which is on here):
//  - ground: a column without any occupied voxel is unknown; by default it costs
//    `unknown_cost` (128, below lethal) and is assumed to be ground at the ground height, so
//    the grid A*, the ground motion validator and the drivable surfaces (MM-PRM ground nodes)
//    drive through it at that cost without any planner setting. 255 keeps it unknown (the
//    planner's allow_unknown decides), 0 makes it free (Nav2 track_unknown_space: false).
//  - flight: the distance field counts unknown voxels as occupied (`unknown_blocks_flight`),
//    so DistanceField::distance() is the distance to the nearest voxel not known to be free
//    and every air query (segmentClear, SphereClearance, clearBall) refuses unexplored space.

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/scenario_maps.hpp"

namespace morphnav::mapping {

struct LiveMapParams {
  core::Aabb bounds;           ///< map extent (costmap x-y, distance field box), map frame
  double ground_height = 0.0;  ///< assumed ground under unknown cells, m
  CostmapParams costmap;       ///< resolution = OctoMap voxel = costmap cell
  /// Ground-planning cost of unknown cells: 0..252 drivable at that cost, 255 unknown.
  std::uint8_t unknown_cost = 128;
  /// Ground: unknown cells this close (m) to a known obstacle cell are obstacles too
  /// (CostmapParams::unknown_obstacle_extension): the unseen continuation of a wall. 0.3 m keeps
  /// the footprint of a robot turning round a wall end off the part behind the corner that its
  /// forward camera cannot see (closer than the D455's 0.4 m minimum range, or out of view).
  double unknown_obstacle_extension = 0.3;
  bool unknown_blocks_flight = true;  ///< distance field: unknown voxels count as occupied
  /// Keep the costmap's observation layer (Costmap2D::unseen, CostmapParams::track_unseen): the
  /// local planner keeps the footprint off cells never observed. Unknown ground stays
  /// plannable at `unknown_cost`; only where the body goes next must have been seen free.
  bool track_unseen = true;
  /// The observation layer covers unknown cells this close to a known obstacle (m, at most
  /// distance_max): 1.0 reaches past a 0.8 m shelf end whose face is below the camera's minimum
  /// range while the robot rounds it, and leaves the open floor (its start) to the planners.
  double unseen_shadow = 1.0;
  /// Truncation of the distance field, m: an update recomputes the voxels within it of the
  /// change (from sources within twice it). Covers the UAS sphere (0.52 m for the M4) plus
  /// margin; larger values give larger clearance balls but costlier updates. The costmap's
  /// obstacleDistance() saturates at max(inflation radius, this) for the same reason.
  double distance_max = 1.0;
  double distance_resolution = 0.0;     ///< 0: the OctoMap resolution
  double surface_min_clearance = 0.39;  ///< UGV circumscribed radius (room to turn), m
  bool surfaces = true;
  bool distance_field = true;
  /// Defer the distance field's updates until syncDistanceField(): the changed boxes are kept
  /// and applied as one window update (equal to updating at every flush). The field is then
  /// stale between syncs — for an owner that knows when the field is read (the roadmap and its
  /// plans, flights), not for one that reads maps() at any time. The update is the costliest
  /// layer (about 14 % of a full-stack mission's CPU) and nothing reads it while the robot drives.
  bool lazy_distance_field = false;
  bool discretize = false;  ///< OctoMap's discretized insertion (one ray per end voxel)
  /// Endpoints are moved this far along their ray, m (< resolution / 2): an exact surface hit
  /// (simulated depth) then marks the voxel inside the surface, as the geometry fill does.
  double endpoint_push = 1e-4;

  /// Bounds, ground height, robot profile and mapping block of a scenario (not its obstacles).
  static LiveMapParams fromScenario(const world::Scenario& scenario);
};

/// What one insertion did.
struct LiveMapUpdate {
  std::size_t points = 0;          ///< rays inserted
  std::size_t voxels_updated = 0;  ///< OctoMap keys updated (free + occupied)
  std::size_t voxels_changed = 0;  ///< of which changed class (unknown / free / occupied)
  bool changed = false;            ///< layers were updated (revision incremented)
  core::Aabb region;               ///< box of the changed voxels (valid when changed)
};

class LiveMap {
 public:
  explicit LiveMap(const LiveMapParams& params);
  /// From a scenario's bounds, ground height, robot profile and mapping parameters only.
  explicit LiveMap(const world::Scenario& scenario);

  /// Points in the frame whose pose in the map is `camera_in_map` (the optical frame for depth
  /// cameras). Rays from the camera centre clear free space; points beyond `max_range_m`
  /// clear up to it and mark nothing. Throws std::invalid_argument on non-finite points or
  /// pose, or max_range_m <= 0.
  LiveMapUpdate insertDepthFrame(const std::vector<Eigen::Vector3f>& points_in_camera,
                                 const core::Pose3& camera_in_map, double max_range_m);
  /// A depth image (optical frame pose in the frame), every `stride`-th pixel in u and v;
  /// pixels with depth 0 / non-finite carry no return and are skipped.
  LiveMapUpdate insertDepthImage(const DepthFrame& frame, int stride, double max_range_m);

  /// insertDepthFrame / insertDepthImage without the layer update: only the OctoMap changes,
  /// and the changed box is remembered until flushLayers(). This is how a sensor rate above the
  /// layers' update rate is served (Nav2's costmap update_frequency): the OctoMap insertion is
  /// proportional to the rays, the layer update to the changed box, and one flush over the
  /// union of several frames' boxes costs about what one frame's update does.
  LiveMapUpdate integrateDepthFrame(const std::vector<Eigen::Vector3f>& points_in_camera,
                                    const core::Pose3& camera_in_map, double max_range_m);
  LiveMapUpdate integrateDepthImage(const DepthFrame& frame, int stride, double max_range_m);
  /// Brings every layer up to date with what was integrated since the last flush, then
  /// increments the revision and calls the change callback once. False (and nothing is
  /// touched) when no voxel changed class.
  bool flushLayers();
  bool hasPendingChanges() const;
  /// lazy_distance_field: brings the distance field up to date with every flushed change; no
  /// revision step. False when it already was.
  bool syncDistanceField();
  /// Box of the voxels changed by integrations since the last flush (empty box when none).
  const core::Aabb& pendingRegion() const { return pending_any_; }

  /// Rebuilds everything from scratch from keyframe clouds (points in the camera frame, as for
  /// insertDepthFrame) at corrected poses: after a loop closure. One revision step.
  void reanchor(const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes,
                double max_range_m);
  /// Same, with the range the frames were inserted with last (default 6 m).
  void reanchor(const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes);

  /// The robot stands here (on the ground, `footprint` at `pose`, shrunk by `shrink` m for the
  /// pose's error): those cells are observed from now on (Nav2's footprint clearing, for the
  /// observation layer and the wall extension). The unseen flags change at once; new cells
  /// join the pending region, so the next flushLayers() brings the costs up to date.
  void markTraversed(const core::Pose2& pose, const robot::BoxSize& footprint, double shrink);

  const ScenarioMaps& maps() const { return maps_; }
  const LiveMapParams& params() const { return params_; }
  /// Increments whenever a layer changes (insertion that changed a voxel's class, reanchor).
  std::uint64_t revision() const { return revision_; }
  /// Box of the voxels that changed class in the last change (whole bounds after reanchor).
  const core::Aabb& lastChangedRegion() const { return last_region_; }
  /// Called after every change, with lastChangedRegion(), once all layers are up to date.
  void setChangeCallback(std::function<void(const core::Aabb&)> callback) {
    callback_ = std::move(callback);
  }

 private:
  static std::vector<Eigen::Vector3f> depthImagePoints(const DepthFrame& frame, int stride);
  void rebuildAll();
  void updateLayers(const core::Aabb& occupancy_changed, const core::Aabb& any_changed);
  void extractSurfaces();
  void notify(const core::Aabb& region);

  LiveMapParams params_;
  ScenarioMaps maps_;
  std::uint64_t revision_ = 0;
  core::Aabb last_region_;
  core::Aabb pending_occ_, pending_any_;  ///< changed since the last flush (empty: min > max)
  core::Aabb pending_field_;              ///< lazy_distance_field: flushed, not yet in the field
  double last_max_range_ = 6.0;
  std::function<void(const core::Aabb&)> callback_;
};

}  // namespace morphnav::mapping
