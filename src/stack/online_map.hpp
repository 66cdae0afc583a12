#pragma once
// The robot's map built from its own camera while it moves (`--map online`): every depth frame
// of the D455 goes into a mapping::LiveMap at the pose the robot believes the camera had when the
// frame was captured (the SLAM's camera pose, or ground truth with --perception truth), and the
// layers (costmap, drivable surfaces, distance field) are brought up to date at most every
// `layer_period_s` — the sensor rate and the layers' rate are decoupled as in Nav2's costmap
// (observation buffer at the sensor rate, update_frequency for the layers). After each layer
// update that changed something, the owner repairs the roadmap and tells the executive.
//
// The map starts empty (nothing of the scenario but its bounds and ground height): unknown ground
// is drivable at LiveMapParams::unknown_cost, unknown air is never free for flight.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/live_map.hpp"
#include "robot/robot_profile.hpp"
#include "sim/rgbd_camera.hpp"

namespace morphnav::stack {

struct OnlineMapParams {
  /// Every `stride`-th pixel in u and v becomes a ray: 16 at 640x480 gives 40 x 30 rays, about
  /// 2.2 degrees apart (9 cm at 2.5 m, under two 5 cm voxels). The OctoMap insertion costs in
  /// proportion to rays x range; inflation closes the gaps between hits on a wall.
  int stride = 16;
  /// Rays are cut here: free space is cleared up to it, nothing beyond is marked. The D455's
  /// depth error grows with the square of range (about 2 % at 4 m); RTAB-Map's Grid/RangeMax
  /// default is 5 m.
  double max_range_m = 4.0;
  int insert_every = 1;         ///< insert every n-th camera frame
  double layer_period_s = 0.5;  ///< layers updated (and the planners told) at most this often
  /// After a SLAM loop closure the map is rebuilt from the keyframes' depth clouds at their
  /// corrected poses (thinned to this map's ray density), as RTAB-Map re-assembles its grid
  /// from the optimised graph. Costs about one frame insertion per keyframe.
  bool reanchor_on_loop_closure = true;
  /// Where the robot stands on the ground its footprint is observed (the live map's observation
  /// layer and wall extension spare it), shrunk by this much on every side for the pose's
  /// error, m.
  double standing_shrink_m = 0.05;
};

struct OnlineMapStats {
  int frames_seen = 0;
  int frames_inserted = 0;
  int layer_updates = 0;  ///< flushes that changed something
  std::size_t rays = 0;
  std::size_t voxels_changed = 0;
  double insert_ms = 0.0;  ///< CPU, OctoMap insertion, total
  double layers_ms = 0.0;  ///< CPU, layer updates, total
  int reanchors = 0;       ///< rebuilds from keyframes after loop closures (CPU in insert_ms)
};

class OnlineMap {
 public:
  OnlineMap(const mapping::LiveMapParams& map_params, const OnlineMapParams& params = {});

  /// One camera frame; `camera_in_map` is the optical frame's pose as estimated (not the
  /// frame's ground-truth camera_pose, unless that is the estimate). Integrates into the
  /// OctoMap only; flushIfDue() updates the layers.
  void addFrame(const sim::RgbdFrame& frame, const core::Pose3& camera_in_map);
  /// The robot stands on the ground with `footprint` at `base_in_map` (the estimate): its cells
  /// count as observed from now on (mapping::LiveMap::markTraversed).
  void robotStandsAt(const core::Pose2& base_in_map, const robot::BoxSize& footprint) {
    live_.markTraversed(base_in_map, footprint, params_.standing_shrink_m);
  }
  /// Updates the layers when `now_s` is at least layer_period_s after the last update and
  /// something changed; true when the layers changed (the live map's callback has then run).
  bool flushIfDue(double now_s);
  /// Brings the live map's distance field up to date (the stack defers it:
  /// LiveMapParams::lazy_distance_field); its CPU counts as layer time.
  void syncDistanceField();
  /// Rebuilds the map from keyframe depth clouds (optical frame, metres) at corrected poses;
  /// the layers are rebuilt too (mapping::LiveMap::reanchor).
  void reanchor(const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes);

  const mapping::LiveMap& live() const { return live_; }
  mapping::LiveMap& live() { return live_; }
  const OnlineMapParams& params() const { return params_; }
  const OnlineMapStats& stats() const { return stats_; }

 private:
  OnlineMapParams params_;
  mapping::LiveMap live_;
  OnlineMapStats stats_;
  double last_flush_s_ = -1e9;
};

}  // namespace morphnav::stack
