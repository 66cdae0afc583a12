#include "mapping/occupancy_map.hpp"

#include <cmath>
#include <stdexcept>

#include <octomap/OcTree.h>

namespace morphnav::mapping {
namespace {

octomap::point3d toOcto(const core::Vec3& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// Voxel index range [lo, hi] whose centres ((k + 0.5) res) lie in [a, b].
void centreRange(double a, double b, double res, long& lo, long& hi) {
  lo = static_cast<long>(std::ceil(a / res - 0.5 - 1e-9));
  hi = static_cast<long>(std::floor(b / res - 0.5 + 1e-9));
}

}  // namespace

OccupancyMap::OccupancyMap(double resolution)
    : tree_(std::make_unique<octomap::OcTree>(resolution)) {
  if (!(resolution > 0.0)) throw std::invalid_argument("OccupancyMap: resolution must be > 0");
}
OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

double OccupancyMap::resolution() const {
  return tree_->getResolution();
}

void OccupancyMap::fillFromWorld(const world::World& world, bool include_ground) {
  const double res = resolution();
  const float occ = tree_->getClampingThresMaxLog();
  const auto mark = [&](long i, long j, long k) {
    const octomap::point3d c(static_cast<float>((i + 0.5) * res),
                             static_cast<float>((j + 0.5) * res),
                             static_cast<float>((k + 0.5) * res));
    tree_->setNodeValue(c, occ, true);
  };
  for (const world::Solid& s : world.solids()) {
    const core::Aabb b = s.aabb();
    long i0, i1, j0, j1, k0, k1;
    centreRange(b.min.x(), b.max.x(), res, i0, i1);
    centreRange(b.min.y(), b.max.y(), res, j0, j1);
    centreRange(b.min.z(), b.max.z(), res, k0, k1);
    for (long i = i0; i <= i1; ++i) {
      for (long j = j0; j <= j1; ++j) {
        const double x = (i + 0.5) * res, y = (j + 0.5) * res;
        if (!s.footprintContains(x, y)) continue;
        // Platform interior columns: only the top layer (a side column has a neighbour
        // centre outside the footprint).
        const bool side = !s.footprintContains(x - res, y) || !s.footprintContains(x + res, y) ||
                          !s.footprintContains(x, y - res) || !s.footprintContains(x, y + res);
        for (long k = (s.platform && !side) ? k1 : k0; k <= k1; ++k)
          mark(i, j, k);
      }
    }
  }
  if (include_ground) {
    const core::Aabb& b = world.bounds();
    long i0, i1, j0, j1;
    centreRange(b.min.x(), b.max.x(), res, i0, i1);
    centreRange(b.min.y(), b.max.y(), res, j0, j1);
    // The layer whose centre lies in [ground - res, ground).
    const long k = static_cast<long>(std::floor(world.groundHeight() / res)) - 1;
    for (long i = i0; i <= i1; ++i) {
      for (long j = j0; j <= j1; ++j) {
        const double x = (i + 0.5) * res, y = (j + 0.5) * res;
        if (world.surfaceHeightAt(x, y) > world.groundHeight()) continue;  // under a platform
        mark(i, j, k);
      }
    }
  }
  tree_->updateInnerOccupancy();
  tree_->prune();
  unknown_is_free_ = true;
}

void OccupancyMap::insertPointCloud(const PointCloud& points, const core::Vec3& sensor_origin,
                                    const InsertOptions& options) {
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points)
    cloud.push_back(p.x(), p.y(), p.z());
  tree_->insertPointCloud(cloud, toOcto(sensor_origin), options.max_range, options.lazy_eval,
                          options.discretize);
}

void OccupancyMap::insertOccupiedPoints(const PointCloud& points) {
  const float occ = tree_->getClampingThresMaxLog();
  for (const auto& p : points)
    tree_->setNodeValue(octomap::point3d(p.x(), p.y(), p.z()), occ, true);
  tree_->updateInnerOccupancy();
}

PointCloud depthFrameToPoints(const DepthFrame& frame) {
  const CameraIntrinsics& k = frame.intrinsics;
  if (frame.depth_m.size() != static_cast<std::size_t>(k.width) * k.height) {
    throw std::invalid_argument("depth frame: image size does not match the intrinsics");
  }
  const Eigen::Matrix3f r = frame.camera_pose.orientation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = frame.camera_pose.position.cast<float>();
  PointCloud out;
  out.reserve(frame.depth_m.size());
  const float fx = static_cast<float>(1.0 / k.fx), fy = static_cast<float>(1.0 / k.fy);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float z = frame.depth_m[static_cast<std::size_t>(v) * k.width + u];
      if (!std::isfinite(z) || z <= 0.0f) continue;
      const Eigen::Vector3f ray((u - static_cast<float>(k.cx)) * fx,
                                (v - static_cast<float>(k.cy)) * fy, 1.0f);
      out.push_back(t + r * (ray * z));
    }
  }
  return out;
}

std::size_t OccupancyMap::insertDepthFrame(const DepthFrame& frame, const InsertOptions& options) {
  const PointCloud pts = depthFrameToPoints(frame);
  insertPointCloud(pts, frame.camera_pose.position, options);
  return pts.size();
}

void OccupancyMap::updateInner() {
  tree_->updateInnerOccupancy();
}

std::optional<bool> OccupancyMap::occupiedAt(const core::Vec3& p) const {
  const octomap::OcTreeNode* n = tree_->search(toOcto(p));
  if (!n) {
    if (unknown_is_free_) return false;
    return std::nullopt;
  }
  return tree_->isNodeOccupied(n);
}

core::Aabb OccupancyMap::knownBounds() const {
  double x0, y0, z0, x1, y1, z1;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  return {{x0, y0, z0}, {x1, y1, z1}};
}

MapStats OccupancyMap::stats() const {
  MapStats s;
  const unsigned max_depth = tree_->getTreeDepth();
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const std::size_t n = std::size_t{1} << (3 * (max_depth - it.getDepth()));
    (tree_->isNodeOccupied(*it) ? s.occupied_voxels : s.free_voxels) += n;
    ++s.leaf_nodes;
  }
  s.memory_bytes = tree_->memoryUsage();
  return s;
}

void OccupancyMap::saveBt(const std::filesystem::path& path) const {
  if (!tree_->writeBinaryConst(path.string())) {
    throw std::runtime_error(path.string() + ": cannot write OctoMap file");
  }
}

OccupancyMap OccupancyMap::loadBt(const std::filesystem::path& path) {
  OccupancyMap map;
  if (!std::filesystem::is_regular_file(path) || !map.tree_->readBinary(path.string())) {
    throw std::runtime_error(path.string() + ": not a readable OctoMap .bt file");
  }
  return map;
}

}  // namespace morphnav::mapping
