#pragma once
// The 3D map: an OctoMap OcTree (default 0.05 m voxels), filled from scenario geometry, from
// point clouds with a sensor origin (ray casting free space) or from depth frames.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"
#include "world/world.hpp"

namespace octomap {
class OcTree;
}

namespace morphnav::mapping {

using PointCloud = std::vector<Eigen::Vector3f>;

/// Pinhole intrinsics of a depth image (pixels).
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 385.0, fy = 385.0, cx = 319.5, cy = 239.5;
};

/// A depth image in metres (row-major, width x height; 0 or non-finite = no return) and the
/// pose of the camera's optical frame (z forward, x right, y down) in the map frame.
struct DepthFrame {
  CameraIntrinsics intrinsics;
  std::vector<float> depth_m;
  core::Pose3 camera_pose;
};

struct InsertOptions {
  double max_range = 6.0;   ///< m; longer rays clear free space up to here but mark nothing
  bool discretize = false;  ///< OctoMap's discretized insertion (one ray per end voxel)
  bool lazy_eval = false;   ///< skip inner-node updates (call updateInner() afterwards)
};

struct MapStats {
  std::size_t occupied_voxels = 0;  ///< at full resolution (pruned leaves expanded)
  std::size_t free_voxels = 0;
  std::size_t leaf_nodes = 0;
  std::size_t memory_bytes = 0;
};

/// Checks the node data of an OctoMap .bt file (after its header) without recursion: "" when
/// it is one well-formed tree of at most 16 levels, else what is wrong.
std::string checkBtTree(std::string_view data);

class OccupancyMap {
 public:
  explicit OccupancyMap(double resolution = 0.05);
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  double resolution() const;
  /// Marks every voxel whose centre lies inside an obstacle (closed set) as occupied; platforms
  /// as a shell (the one-voxel top layer and their side columns), and the one-voxel layer just
  /// below the ground plane across the world bounds except under platforms -- what a camera
  /// could see, so the costmap reads both kinds of map the same way. Space not marked counts
  /// as free (unknownIsFree() becomes true): the geometry is complete.
  void fillFromWorld(const world::World& world, bool include_ground = true);
  /// Points in the map frame, rays from `sensor_origin` (OctoMap insertPointCloud).
  void insertPointCloud(const PointCloud& points, const core::Vec3& sensor_origin,
                        const InsertOptions& options = {});
  /// Marks the points' voxels occupied without ray casting (a recorded cloud with no sensor
  /// origin, e.g. a scenario's point_cloud file).
  void insertOccupiedPoints(const PointCloud& points);
  /// Back-projects the depth image (every pixel) and inserts it from the camera centre.
  /// Returns the number of points inserted.
  std::size_t insertDepthFrame(const DepthFrame& frame, const InsertOptions& options = {});
  /// Recomputes inner nodes after lazy insertions.
  void updateInner();

  /// True / false / unknown (nullopt) at a point.
  std::optional<bool> occupiedAt(const core::Vec3& p) const;
  bool unknownIsFree() const { return unknown_is_free_; }
  void setUnknownIsFree(bool v) { unknown_is_free_ = v; }

  /// Axis-aligned bounds of the known voxels (min/max of the tree's metric extent).
  core::Aabb knownBounds() const;
  MapStats stats() const;

  /// OctoMap binary .bt (maximum-likelihood occupancy). Throws std::runtime_error.
  void saveBt(const std::filesystem::path& path) const;
  static OccupancyMap loadBt(const std::filesystem::path& path);

  const octomap::OcTree& tree() const { return *tree_; }
  octomap::OcTree& tree() { return *tree_; }

 private:
  std::unique_ptr<octomap::OcTree> tree_;
  bool unknown_is_free_ = false;
};

/// Back-projection of a depth frame into map-frame points (pixels with non-finite or <= 0
/// depth skipped). Points beyond the insertion range are kept: OctoMap clears free space along
/// them up to max_range and marks nothing.
PointCloud depthFrameToPoints(const DepthFrame& frame);

}  // namespace morphnav::mapping
