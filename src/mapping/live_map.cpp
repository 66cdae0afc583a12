#include "mapping/live_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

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
  c.track_unseen = p.track_unseen;
  c.unseen_shadow = p.unseen_shadow;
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

void checkPose(const core::Pose3& pose) {
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite() ||
      !(pose.orientation.norm() > 1e-9)) {
    throw std::invalid_argument("LiveMap: camera pose is not finite");
  }
}

// Camera-frame point `i` to the map frame (r: the camera's rotation), the endpoint moved `push`
// further along its ray.
void checkPoint(const Eigen::Vector3f& pt, std::size_t i) {
  if (!pt.allFinite()) {
    throw std::invalid_argument("LiveMap: point " + std::to_string(i) +
                                " is not finite (drop no-return pixels before inserting)");
  }
}

octomap::point3d toMapPoint(const Eigen::Vector3f& pt, std::size_t i, const Eigen::Matrix3d& r,
                            const core::Vec3& position, double push) {
  checkPoint(pt, i);
  const core::Vec3 ray = r * pt.cast<double>();
  const double len = ray.norm();
  const core::Vec3 p = position + (len > 0.0 ? ray * (1.0 + push / len) : ray);
  return {float(p.x()), float(p.y()), float(p.z())};
}

// Camera-frame points to the map frame, each endpoint moved `push` further along its ray.
octomap::Pointcloud toMapCloud(const std::vector<Eigen::Vector3f>& pts, const core::Pose3& pose,
                               double push) {
  checkPose(pose);
  const Eigen::Matrix3d r = pose.orientation.normalized().toRotationMatrix();
  octomap::Pointcloud cloud;
  cloud.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    cloud.push_back(toMapPoint(pts[i], i, r, pose.position, push));
  return cloud;
}

octomap::point3d toOcto(const core::Vec3& p) {
  return {float(p.x()), float(p.y()), float(p.z())};
}

// --- Batched insertion -------------------------------------------------------------------------
// OcTree::insertPointCloud updates each key of the frame with updateNode(key, hit, false): a
// search (the early abort at the clamping bound), a descent that expands pruned nodes and
// creates missing ones, and on the way back up a prune attempt or an inner-node update at every
// level. Here the keys are sorted in the tree's depth-first order (Morton code, OctoMap's child
// index bits per level), and one walk over the tree applies all of them: each node is visited
// once, and its prune attempt / inner update is done once, after all its children are final.
// The result is the same tree: a voxel's update does not depend on the other voxels' (the sets
// are disjoint, expanding / pruning keeps every voxel's value), a node is expanded exactly when
// some key below it is not aborted, and the last prune attempt / inner update of a node in
// sequential order also happens after all keys below it, on the same children.

// Spreads the 16 bits of v to every third bit (bit i to bit 3 i).
std::uint64_t spreadBits(std::uint64_t v) {
  v &= 0xffffu;
  v = (v | (v << 16)) & 0x0000ff0000ffull;
  v = (v | (v << 8)) & 0x00f00f00f00full;
  v = (v | (v << 4)) & 0x0c30c30c30c3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

std::uint16_t compactBits(std::uint64_t v) {
  v &= 0x249249249249ull;
  v = (v ^ (v >> 2)) & 0x0c30c30c30c3ull;
  v = (v ^ (v >> 4)) & 0x00f00f00f00full;
  v = (v ^ (v >> 8)) & 0x0000ff0000ffull;
  v = (v ^ (v >> 16)) & 0xffffull;
  return std::uint16_t(v);
}

// Morton code of the key (x in the lowest bit of each level's triple, as OctoMap's child
// index), shifted left by one, with the hit flag in bit 0.
std::uint64_t packUpdate(const octomap::OcTreeKey& key, bool hit) {
  return ((spreadBits(key[0]) | spreadBits(key[1]) << 1 | spreadBits(key[2]) << 2) << 1) |
         std::uint64_t(hit);
}

octomap::OcTreeKey unpackKey(std::uint64_t update) {
  const std::uint64_t m = update >> 1;
  return octomap::OcTreeKey(compactBits(m), compactBits(m >> 1), compactBits(m >> 2));
}

// Sorts by LSD radix over the low bits that differ between the values (one frame's keys span a
// few metres: 2 or 3 passes); measured cheaper than std::sort for one frame's keys.
void radixSort(std::vector<std::uint64_t>& v) {
  if (v.size() < 2) return;
  std::uint64_t differ = 0;
  for (const std::uint64_t x : v)
    differ |= x ^ v.front();
  if (differ == 0) return;
  const int bits = 64 - std::countl_zero(differ);
  constexpr int kMaxDigit = 11;
  const int passes = (bits + kMaxDigit - 1) / kMaxDigit;
  const int digit = (bits + passes - 1) / passes;
  const std::uint64_t mask = (std::uint64_t(1) << digit) - 1;
  std::vector<std::uint64_t> tmp(v.size());
  std::vector<std::size_t> start(std::size_t(1) << digit);
  for (int shift = 0; shift < bits; shift += digit) {
    std::fill(start.begin(), start.end(), 0);
    for (const std::uint64_t x : v)
      ++start[(x >> shift) & mask];
    std::size_t sum = 0;
    for (std::size_t& s : start)
      sum += std::exchange(s, sum);
    for (const std::uint64_t x : v)
      tmp[start[(x >> shift) & mask]++] = x;
    v.swap(tmp);
  }
}

// OcTree::computeUpdate's keys (no bounding box set on the live map's tree), converting each
// point as toMapCloud does: every free key of every ray and the endpoint keys of the rays
// within range, sorted, one per voxel, occupied where any ray ends in it.
std::vector<std::uint64_t> rayUpdates(const octomap::OcTree& tree,
                                      const std::vector<Eigen::Vector3f>& pts,
                                      const core::Pose3& pose, double push,
                                      const octomap::point3d& origin, double max_range) {
  checkPose(pose);
  const Eigen::Matrix3d r = pose.orientation.normalized().toRotationMatrix();
  std::vector<std::uint64_t> out;
  octomap::KeyRay ray;
  // Neighbouring rays cross mostly the same voxels: a small direct-mapped table of the last
  // keys seen drops most repeats before the sort (dense frames repeat each voxel tens of times).
  constexpr int kSeenBits = 12;
  std::vector<std::uint64_t> seen(std::size_t(1) << kSeenBits, ~std::uint64_t(0));
  const auto add = [&](std::uint64_t u) {
    std::uint64_t& slot = seen[(u * 0x9e3779b97f4a7c15ull) >> (64 - kSeenBits)];
    if (slot == u) return;
    slot = u;
    out.push_back(u);
  };
  const auto addRay = [&](const octomap::point3d& end) {
    if (!tree.computeRayKeys(origin, end, ray)) return;
    for (const auto& key : ray)
      add(packUpdate(key, false));
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const octomap::point3d p = toMapPoint(pts[i], i, r, pose.position, push);
    if ((p - origin).norm() <= max_range) {
      addRay(p);
      octomap::OcTreeKey key;
      if (tree.coordToKeyChecked(p, key)) add(packUpdate(key, true));
    } else {  // clears up to max range, marks nothing
      const octomap::point3d direction = (p - origin).normalized();
      addRay(origin + direction * float(max_range));
    }
  }
  radixSort(out);
  // One per voxel; the last of a run has the hit flag if any has (occupied wins over free).
  std::size_t n = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (n > 0 && (out[n - 1] >> 1) == (out[i] >> 1)) {
      out[n - 1] = out[i];
    } else {
      out[n++] = out[i];
    }
  }
  out.resize(n);
  return out;
}

// Applies sorted unique packed updates as updateNode(key, hit, lazy_eval = false) would, one
// after the other, and classifies every voxel before and after (unknown / free / occupied; the
// new log-odds predicted as OctoMap computes it: add, then clamp). Change detection is not
// recorded (the live map's tree never enables it).
class BatchUpdate {
 public:
  explicit BatchUpdate(octomap::OcTree& tree)
      : tree_(tree),
        depth_(tree.getTreeDepth()),
        thres_(tree.getOccupancyThresLog()),
        lo_(tree.getClampingThresMinLog()),
        hi_(tree.getClampingThresMaxLog()),
        hit_log_(tree.getProbHitLog()),
        miss_log_(tree.getProbMissLog()),
        half_(0.5 * tree.getResolution()) {}

  void apply(const std::vector<std::uint64_t>& updates) {
    if (updates.empty()) return;
    const std::uint64_t* b = updates.data();
    const std::uint64_t* e = b + updates.size();
    if (tree_.getRoot() == nullptr) {  // the root is the tree's to create
      record(*b, false, 0.0f);
      tree_.updateNode(unpackKey(*b), bool(*b & 1u), false);
      ++b;
    }
    if (b != e) visit(tree_.getRoot(), 0, b, e, false);
  }

  std::size_t changed = 0;
  core::Aabb occ_box = emptyBox(), any_box = emptyBox();

 private:
  float delta(std::uint64_t u) const { return (u & 1u) ? hit_log_ : miss_log_; }
  // updateNode's early abort: the node is at the bound the update pushes towards.
  bool atBound(float value, float d) const {
    return (d >= 0 && value >= hi_) || (d <= 0 && value <= lo_);
  }
  int classOf(float l) const { return l >= thres_ ? 2 : 1; }

  void record(std::uint64_t u, bool known, float value) {
    const int before = known ? classOf(value) : 0;
    const int after = classOf(std::clamp((known ? value : 0.0f) + delta(u), lo_, hi_));
    if (before == after) return;
    ++changed;
    const octomap::point3d c = tree_.keyToCoord(unpackKey(u));
    const core::Vec3 a(c.x() - half_, c.y() - half_, c.z() - half_);
    const core::Vec3 b(c.x() + half_, c.y() + half_, c.z() + half_);
    any_box.min = any_box.min.cwiseMin(a);
    any_box.max = any_box.max.cwiseMax(b);
    if ((before == 2) != (after == 2)) {
      occ_box.min = occ_box.min.cwiseMin(a);
      occ_box.max = occ_box.max.cwiseMax(b);
    }
  }

  // The updates [b, e) all lie below `node` (at `level`, 0 = root); `created`: the node was
  // created for them. Returns whether any voxel below was written.
  bool visit(octomap::OcTreeNode* node, unsigned level, const std::uint64_t* b,
             const std::uint64_t* e, bool created) {
    if (level == depth_) {  // a voxel: one update
      const float value = node->getLogOdds();
      record(*b, !created, value);
      if (!created && atBound(value, delta(*b))) return false;
      tree_.updateNodeLogOdds(node, delta(*b));
      return true;
    }
    if (!created && !tree_.nodeHasChildren(node)) {
      // A pruned node: every voxel below has its value. Expanded only if one is written.
      const float value = node->getLogOdds();
      if (std::all_of(b, e, [&](std::uint64_t u) { return atBound(value, delta(u)); })) {
        for (const std::uint64_t* u = b; u != e; ++u)
          record(*u, true, value);
        return false;
      }
      tree_.expandNode(node);
    }
    const unsigned shift = 3 * (depth_ - 1 - level) + 1;
    bool written = false;
    for (const std::uint64_t* first = b; first != e;) {
      const unsigned child = unsigned(*first >> shift) & 7u;
      const std::uint64_t* last = first + 1;
      while (last != e && (unsigned(*last >> shift) & 7u) == child)
        ++last;
      const bool exists = tree_.nodeChildExists(node, child);
      octomap::OcTreeNode* c =
          exists ? tree_.getNodeChild(node, child) : tree_.createNodeChild(node, child);
      written = visit(c, level + 1, first, last, !exists) || written;
      first = last;
    }
    if (written && !tree_.pruneNode(node)) node->updateOccupancyChildren();
    return written;
  }

  octomap::OcTree& tree_;
  const unsigned depth_;
  const float thres_, lo_, hi_, hit_log_, miss_log_;
  const double half_;
};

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
      pending_any_(emptyBox()),
      pending_field_(emptyBox()) {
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
  octomap::OcTree& tree = maps_.occupancy.tree();
  const octomap::point3d origin = toOcto(camera_in_map.position);
  std::vector<std::uint64_t> updates;
  if (params_.discretize) {
    const octomap::Pointcloud cloud =
        toMapCloud(points_in_camera, camera_in_map, params_.endpoint_push);
    octomap::KeySet free_cells, occupied_cells;
    tree.computeDiscreteUpdate(cloud, origin, free_cells, occupied_cells, max_range_m);
    updates.reserve(free_cells.size() + occupied_cells.size());
    for (const auto& key : free_cells)
      updates.push_back(packUpdate(key, false));
    for (const auto& key : occupied_cells)
      updates.push_back(packUpdate(key, true));
    std::sort(updates.begin(), updates.end());  // the sets are disjoint: no duplicates
  } else {
    updates = rayUpdates(tree, points_in_camera, camera_in_map, params_.endpoint_push, origin,
                         max_range_m);
  }
  last_max_range_ = max_range_m;
  LiveMapUpdate out;
  out.points = points_in_camera.size();
  BatchUpdate batch(tree);
  batch.apply(updates);
  out.voxels_updated = updates.size();
  out.voxels_changed = batch.changed;
  if (out.voxels_changed == 0) return out;
  pending_any_.min = pending_any_.min.cwiseMin(batch.any_box.min);
  pending_any_.max = pending_any_.max.cwiseMax(batch.any_box.max);
  if (!isEmpty(batch.occ_box)) {
    pending_occ_.min = pending_occ_.min.cwiseMin(batch.occ_box.min);
    pending_occ_.max = pending_occ_.max.cwiseMax(batch.occ_box.max);
  }
  out.region = batch.any_box;
  return out;
}

void LiveMap::markTraversed(const core::Pose2& pose, const robot::BoxSize& footprint,
                            double shrink) {
  if (!maps_.costmap.markTraversed(pose, footprint, shrink)) return;
  const double r = 0.5 * std::hypot(footprint.length, footprint.width);
  pending_any_.min = pending_any_.min.cwiseMin(core::Vec3(pose.x - r, pose.y - r, 0.0));
  pending_any_.max = pending_any_.max.cwiseMax(core::Vec3(pose.x + r, pose.y + r, 0.0));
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
  // With the observation layer, free space seen anew changes costs too.
  const core::Aabb& cost_box = params_.track_unseen ? any_box : occ_box;
  if (!isEmpty(cost_box)) {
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
    maps_.costmap.update(maps_.occupancy, cost_box);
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
    if (isEmpty(box)) return;
    if (params_.lazy_distance_field) {
      pending_field_.min = pending_field_.min.cwiseMin(box.min);
      pending_field_.max = pending_field_.max.cwiseMax(box.max);
    } else {
      maps_.distance_field->update(maps_.occupancy, box);
    }
  }
}

bool LiveMap::syncDistanceField() {
  if (!params_.distance_field || isEmpty(pending_field_)) return false;
  maps_.distance_field->update(maps_.occupancy, pending_field_);
  pending_field_ = emptyBox();
  return true;
}

void LiveMap::reanchor(
    const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes) {
  reanchor(keyframes, last_max_range_);
}

void LiveMap::reanchor(
    const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes,
    double max_range_m) {
  checkRange(max_range_m);
  // Check everything first: a bad keyframe throws before the map is touched.
  for (const auto& [pose, pts] : keyframes) {
    checkPose(pose);
    for (std::size_t i = 0; i < pts.size(); ++i)
      checkPoint(pts[i], i);
  }
  // Into an empty tree by the same batched insertion as every frame (equal to
  // OcTree::insertPointCloud, about 7x less CPU).
  maps_.occupancy = OccupancyMap(params_.costmap.resolution);
  for (const auto& [pose, pts] : keyframes)
    integrateDepthFrame(pts, pose, max_range_m);
  pending_occ_ = pending_any_ = pending_field_ = emptyBox();
  rebuildAll();
  notify(params_.bounds);
}

}  // namespace morphnav::mapping
