#include "mapping/occupancy_map.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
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

std::string checkBtTree(std::string_view data) {
  // OctoMap's binary node: two bytes, 2 bits per child (1,0 free leaf; 0,1 occupied leaf; 1,1
  // inner node, whose own node follows depth first). Its reader recurses once per inner node,
  // so garbage that keeps saying "inner" overflows the stack; walked here with an explicit
  // stack first. A tree of 16-bit keys has at most 16 levels.
  constexpr std::size_t kMaxDepth = 16;
  const auto inner = [&](std::size_t at) {
    int n = 0;
    for (int b = 0; b < 2; ++b) {
      const auto byte = static_cast<unsigned char>(data[at + b]);
      for (int i = 0; i < 4; ++i)
        n += ((byte >> (2 * i)) & 3u) == 3u;
    }
    return n;
  };
  if (data.size() < 2) return "no tree data after the header";
  std::vector<int> pending = {inner(0)};
  std::size_t pos = 2;
  while (!pending.empty()) {
    if (pending.back() == 0) {
      pending.pop_back();
      continue;
    }
    --pending.back();
    if (pending.size() >= kMaxDepth)
      return "the tree is deeper than " + std::to_string(kMaxDepth) + " levels at byte " +
             std::to_string(pos) + " of the data (corrupt)";
    if (data.size() - pos < 2)
      return "the tree data ends early (" + std::to_string(data.size()) + " bytes): truncated";
    pending.push_back(inner(pos));
    pos += 2;
  }
  if (pos != data.size())
    return std::to_string(data.size() - pos) + " bytes after the end of the tree";
  return {};
}

OccupancyMap OccupancyMap::loadBt(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(name + ": not a regular file");
  constexpr std::uintmax_t kMaxBytes = 1ull << 30;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxBytes)
    throw std::runtime_error(name + ": over the 1 GiB limit for .bt files");
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The header as OctoMap writes it: the magic line, then id / size / res lines, then "data".
  std::istringstream head(bytes);
  std::string line;
  if (!std::getline(head, line) || line.rfind("# Octomap OcTree binary file", 0) != 0)
    throw std::runtime_error(name + ": not an OctoMap .bt file (no binary header)");
  bool data = false;
  double res = 0.0;
  std::string id;
  while (!data && std::getline(head, line)) {
    std::istringstream kv(line);
    std::string key;
    kv >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "id")
      kv >> id;
    else if (key == "res")
      kv >> res;
    else if (key == "data")
      data = true;
    else if (key != "size")
      throw std::runtime_error(name + ": unknown .bt header line '" + line + "'");
  }
  if (!data) throw std::runtime_error(name + ": .bt header without a 'data' line");
  if (id != "OcTree") throw std::runtime_error(name + ": a .bt of '" + id + "', not an OcTree");
  if (!(res >= 0.001 && res <= 10.0))
    throw std::runtime_error(name + ": .bt resolution " + std::to_string(res) +
                             " m is not in [0.001, 10]");
  const auto data_at = static_cast<std::size_t>(head.tellg());
  if (const std::string why = checkBtTree(std::string_view(bytes).substr(data_at)); !why.empty())
    throw std::runtime_error(name + ": " + why);
  OccupancyMap map;
  std::istringstream s(bytes);
  if (!map.tree_->readBinary(s))
    throw std::runtime_error(name + ": not a readable OctoMap .bt file");
  return map;
}

}  // namespace morphnav::mapping
