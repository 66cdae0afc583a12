#include "mapping/live_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <octomap/OcTree.h>

namespace morphnav::mapping {
namespace {

// An empty box (min > max) that any point extends.
core::Aabb emptyBox() {
  const double inf = std::numeric_limits<double>::infinity();
  return {core::Vec3::Constant(inf), core::Vec3::Constant(-inf)};
}

bool isEmpty(const core::Aabb& b) {
  return !(b.min.array() <= b.max.array()).all();
}

void validate(const LiveMapParams& p) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("LiveMap: " + what);
  };
  if (!p.bounds.min.allFinite() || !p.bounds.max.allFinite() ||
      !(p.bounds.min.array() < p.bounds.max.array()).all()) {
    fail("bounds must be finite with min < max on every axis");
  }
  if (!std::isfinite(p.ground_height)) fail("ground_height must be finite");
  if (!(p.costmap.resolution > 0.0)) fail("costmap.resolution must be > 0");
  if (p.unknown_cost == kInscribedInflatedObstacle || p.unknown_cost == kLethalObstacle) {
    fail("unknown_cost must be 0..252 (drivable at that cost) or 255 (unknown), got " +
         std::to_string(int(p.unknown_cost)));
  }
  if (!(p.unknown_obstacle_extension >= 0.0) || !std::isfinite(p.unknown_obstacle_extension)) {
    fail("unknown_obstacle_extension must be finite and >= 0 (m)");
  }
  if (!(p.distance_max > 0.0) || !std::isfinite(p.distance_max)) {
    fail("distance_max must be finite and > 0 (m)");
  }
  if (!(p.distance_resolution >= 0.0)) fail("distance_resolution must be >= 0 (0: map's)");
  if (!(p.endpoint_push >= 0.0 && p.endpoint_push < 0.5 * p.costmap.resolution)) {
    fail("endpoint_push must be in [0, resolution / 2) (m)");
  }
}

CostmapParams withPolicy(CostmapParams c, const LiveMapParams& p) {
  c.unknown_cost = p.unknown_cost;
  c.unknown_obstacle_extension = p.unknown_obstacle_extension;
  // A finite cap keeps obstacleDistance() of incremental updates equal to a full build.
  c.distance_max = std::max(c.inflation_radius, p.distance_max);
  return c;
}

void checkRange(double max_range_m) {
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) {
    throw std::invalid_argument("LiveMap: max_range_m must be finite and > 0, got " +
                                std::to_string(max_range_m));
  }
}

// Camera-frame points to the map frame, each endpoint moved `push` further along its ray.
octomap::Pointcloud toMapCloud(const std::vector<Eigen::Vector3f>& pts, const core::Pose3& pose,
                               double push) {
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite() ||
      !(pose.orientation.norm() > 1e-9)) {
    throw std::invalid_argument("LiveMap: camera pose is not finite");
  }
  const Eigen::Matrix3d r = pose.orientation.normalized().toRotationMatrix();
  octomap::Pointcloud cloud;
  cloud.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) {
      throw std::invalid_argument("LiveMap: point " + std::to_string(i) +
                                  " is not finite (drop no-return pixels before inserting)");
    }
    const core::Vec3 ray = r * pts[i].cast<double>();
    const double len = ray.norm();
    const core::Vec3 p = pose.position + (len > 0.0 ? ray * (1.0 + push / len) : ray);
    cloud.push_back(float(p.x()), float(p.y()), float(p.z()));
  }
  return cloud;
}

octomap::point3d toOcto(const core::Vec3& p) {
  return {float(p.x()), float(p.y()), float(p.z())};
}

}  // namespace

LiveMapParams LiveMapParams::fromScenario(const world::Scenario& sc) {
  LiveMapParams p;
  p.bounds = sc.world.bounds();
  p.ground_height = sc.world.groundHeight();
  p.costmap = CostmapParams::fromProfile(sc.robot, sc.mapping);
  p.surface_min_clearance = sc.robot.ugv.circumscribedRadius();
  // Room for the UAS sphere plus the field's own sqrt(3) res conservatism and some margin.
  p.distance_max = std::max(p.distance_max, sc.robot.uas.boundingSphereRadius() +
                                                2.0 * std::sqrt(3.0) * p.costmap.resolution + 0.2);
  return p;
}

LiveMap::LiveMap(const LiveMapParams& params)
    : params_((validate(params), params)),
      maps_{OccupancyMap(params.costmap.resolution),
            CostmapBuilder(params.bounds, params.ground_height, withPolicy(params.costmap, params)),
            std::nullopt, std::nullopt, 0},
      pending_occ_(emptyBox()),
      pending_any_(emptyBox()) {
  rebuildAll();
}

LiveMap::LiveMap(const world::Scenario& scenario)
    : LiveMap(LiveMapParams::fromScenario(scenario)) {}

void LiveMap::extractSurfaces() {
  maps_.surfaces = DrivableSurfaces::extract(maps_.costmap, params_.surface_min_clearance);
}

void LiveMap::rebuildAll() {
  maps_.costmap.build(maps_.occupancy);
  if (params_.surfaces) extractSurfaces();
  if (params_.distance_field) {
    maps_.distance_field =
        DistanceField::fromMap(maps_.occupancy, params_.bounds, params_.unknown_blocks_flight,
                               params_.distance_resolution, params_.distance_max);
  }
}

void LiveMap::notify(const core::Aabb& region) {
  last_region_ = region;
  ++revision_;
  if (callback_) callback_(region);
}

LiveMapUpdate LiveMap::integrateDepthFrame(const std::vector<Eigen::Vector3f>& points_in_camera,
                                           const core::Pose3& camera_in_map, double max_range_m) {
  checkRange(max_range_m);
  const octomap::Pointcloud cloud =
      toMapCloud(points_in_camera, camera_in_map, params_.endpoint_push);
  last_max_range_ = max_range_m;
  octomap::OcTree& tree = maps_.occupancy.tree();
  octomap::KeySet free_cells, occupied_cells;
  const octomap::point3d origin = toOcto(camera_in_map.position);
  if (params_.discretize) {
    tree.computeDiscreteUpdate(cloud, origin, free_cells, occupied_cells, max_range_m);
  } else {
    tree.computeUpdate(cloud, origin, free_cells, occupied_cells, max_range_m);
  }
  // Same updates as OcTree::insertPointCloud, classifying each key before and after (the new
  // log-odds is predicted as OctoMap computes it: add, then clamp) to find what changed.
  const float thres = tree.getOccupancyThresLog();
  const float lo = tree.getClampingThresMinLog(), hi = tree.getClampingThresMaxLog();
  const double half = 0.5 * tree.getResolution();
  core::Aabb occ_box = emptyBox(), any_box = emptyBox();
  LiveMapUpdate out;
  out.points = cloud.size();
  const auto apply = [&](const octomap::OcTreeKey& key, bool hit) {
    const octomap::OcTreeNode* n = tree.search(key);
    const int before = n ? (n->getLogOdds() >= thres ? 2 : 1) : 0;
    const float l = std::clamp(
        (n ? n->getLogOdds() : 0.0f) + (hit ? tree.getProbHitLog() : tree.getProbMissLog()), lo,
        hi);
    const int after = l >= thres ? 2 : 1;
    tree.updateNode(key, hit, false);
    ++out.voxels_updated;
    if (before == after) return;
    ++out.voxels_changed;
    const octomap::point3d c = tree.keyToCoord(key);
    const core::Vec3 a(c.x() - half, c.y() - half, c.z() - half);
    const core::Vec3 b(c.x() + half, c.y() + half, c.z() + half);
    any_box.min = any_box.min.cwiseMin(a);
    any_box.max = any_box.max.cwiseMax(b);
    if ((before == 2) != (after == 2)) {
      occ_box.min = occ_box.min.cwiseMin(a);
      occ_box.max = occ_box.max.cwiseMax(b);
    }
  };
  for (const auto& key : free_cells)
    apply(key, false);
  for (const auto& key : occupied_cells)
    apply(key, true);
  if (out.voxels_changed == 0) return out;
  pending_any_.min = pending_any_.min.cwiseMin(any_box.min);
  pending_any_.max = pending_any_.max.cwiseMax(any_box.max);
  if (!isEmpty(occ_box)) {
    pending_occ_.min = pending_occ_.min.cwiseMin(occ_box.min);
    pending_occ_.max = pending_occ_.max.cwiseMax(occ_box.max);
  }
  out.region = any_box;
  return out;
}

bool LiveMap::hasPendingChanges() const {
  return !isEmpty(pending_any_);
}

bool LiveMap::flushLayers() {
  if (!hasPendingChanges()) return false;
  const core::Aabb occ = pending_occ_, any = pending_any_;
  pending_occ_ = pending_any_ = emptyBox();
  updateLayers(occ, any);
  notify(any);
  return true;
}

LiveMapUpdate LiveMap::insertDepthFrame(const std::vector<Eigen::Vector3f>& points_in_camera,
                                        const core::Pose3& camera_in_map, double max_range_m) {
  LiveMapUpdate out = integrateDepthFrame(points_in_camera, camera_in_map, max_range_m);
  out.changed = flushLayers();
  if (out.changed) out.region = last_region_;
  return out;
}

std::vector<Eigen::Vector3f> LiveMap::depthImagePoints(const DepthFrame& frame, int stride) {
  const CameraIntrinsics& k = frame.intrinsics;
  if (stride < 1) throw std::invalid_argument("LiveMap: stride must be >= 1");
  if (k.width <= 0 || k.height <= 0 || !(k.fx > 0.0) || !(k.fy > 0.0) ||
      frame.depth_m.size() != std::size_t(k.width) * k.height) {
    throw std::invalid_argument("LiveMap: depth image size does not match the intrinsics");
  }
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(frame.depth_m.size() / (std::size_t(stride) * stride) + 1);
  for (int v = 0; v < k.height; v += stride) {
    for (int u = 0; u < k.width; u += stride) {
      const float z = frame.depth_m[std::size_t(v) * k.width + u];
      if (!std::isfinite(z) || z <= 0.0f) continue;  // no return
      pts.emplace_back(float((u - k.cx) / k.fx) * z, float((v - k.cy) / k.fy) * z, z);
    }
  }
  return pts;
}

LiveMapUpdate LiveMap::insertDepthImage(const DepthFrame& frame, int stride, double max_range_m) {
  return insertDepthFrame(depthImagePoints(frame, stride), frame.camera_pose, max_range_m);
}

LiveMapUpdate LiveMap::integrateDepthImage(const DepthFrame& frame, int stride,
                                           double max_range_m) {
  return integrateDepthFrame(depthImagePoints(frame, stride), frame.camera_pose, max_range_m);
}

void LiveMap::updateLayers(const core::Aabb& occ_box, const core::Aabb& any_box) {
  if (!isEmpty(occ_box)) {
    // Surfaces are a global labelling (a change can merge or split components anywhere), so
    // they are re-extracted, but only when a cell the labelling reads actually changed.
    const Costmap2D& cm = maps_.costmap.costmap();
    const std::size_t n = cm.cellCount();
    std::vector<std::uint8_t> cost_before;
    std::vector<float> elev_before, dist_before;
    if (params_.surfaces) {
      cost_before.assign(cm.data(), cm.data() + n);
      elev_before.assign(cm.elevationData(), cm.elevationData() + n);
      dist_before = maps_.costmap.obstacleDistance();
    }
    maps_.costmap.update(maps_.occupancy, occ_box);
    if (params_.surfaces) {
      const bool same =
          std::memcmp(cost_before.data(), cm.data(), n) == 0 &&
          std::memcmp(elev_before.data(), cm.elevationData(), n * sizeof(float)) == 0 &&
          dist_before == maps_.costmap.obstacleDistance();
      if (!same) extractSurfaces();
    }
  }
  if (params_.distance_field) {
    // Free <-> unknown matters to the field only when unknown blocks flight.
    const core::Aabb& box = params_.unknown_blocks_flight ? any_box : occ_box;
    if (!isEmpty(box)) maps_.distance_field->update(maps_.occupancy, box);
  }
}

void LiveMap::reanchor(
    const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes) {
  reanchor(keyframes, last_max_range_);
}

void LiveMap::reanchor(
    const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes,
    double max_range_m) {
  checkRange(max_range_m);
  // Convert everything first: a bad keyframe throws before the map is touched.
  std::vector<octomap::Pointcloud> clouds;
  clouds.reserve(keyframes.size());
  for (const auto& [pose, pts] : keyframes)
    clouds.push_back(toMapCloud(pts, pose, params_.endpoint_push));
  OccupancyMap fresh(params_.costmap.resolution);
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    fresh.tree().insertPointCloud(clouds[i], toOcto(keyframes[i].first.position), max_range_m,
                                  false, params_.discretize);
  }
  maps_.occupancy = std::move(fresh);
  last_max_range_ = max_range_m;
  pending_occ_ = pending_any_ = emptyBox();
  rebuildAll();
  notify(params_.bounds);
}

}  // namespace morphnav::mapping
