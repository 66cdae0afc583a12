#include "mapping/costmap_builder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "mapping/edt.hpp"

namespace morphnav::mapping {
namespace {

constexpr std::uint8_t kRawFree = 0, kRawLethal = 1, kRawUnknown = 2;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Span {
  float z0, z1;
};

}  // namespace

CostmapParams CostmapParams::fromProfile(const robot::RobotProfile& profile,
                                         const world::MapSettings& s) {
  CostmapParams p;
  p.resolution = s.resolution;
  p.band_min = s.band_min;
  p.band_max = profile.ugv.height + s.band_margin;
  p.inscribed_radius = profile.ugv.inscribedRadius();
  p.inflation_radius = std::max(s.inflation_radius, p.inscribed_radius);
  p.cost_scaling = s.cost_scaling;
  p.floor_thickness = std::max(p.floor_thickness, 2.0 * s.resolution);
  return p;
}

std::uint8_t inflationCost(double distance, const CostmapParams& p) {
  if (distance <= 0.0) return kLethalObstacle;
  if (distance <= p.inscribed_radius) return kInscribedInflatedObstacle;
  if (distance > p.inflation_radius) return kFreeSpace;
  const double factor = std::exp(-p.cost_scaling * (distance - p.inscribed_radius));
  return static_cast<std::uint8_t>((kInscribedInflatedObstacle - 1) * factor);
}

CostmapBuilder::CostmapBuilder(const core::Aabb& area, double ground_height,
                               const CostmapParams& params)
    : params_(params), ground_height_(ground_height) {
  const double res = params.resolution;
  if (!(res > 0.0)) throw std::invalid_argument("CostmapBuilder: resolution must be > 0");
  if (!(params.distance_max > 0.0)) {
    throw std::invalid_argument("CostmapBuilder: distance_max must be > 0 (m)");
  }
  if (params.track_unseen &&
      !(params.unseen_shadow >= 0.0 && params.unseen_shadow <= params.distance_max &&
        params.distance_max > params.inflation_radius)) {
    throw std::invalid_argument(
        "CostmapBuilder: with track_unseen, unseen_shadow must be in [0, distance_max] and "
        "distance_max above the inflation radius (m)");
  }
  if (params.track_unseen && params.unseen_cost >= kInscribedInflatedObstacle) {
    throw std::invalid_argument("CostmapBuilder: unseen_cost must be 0..252");
  }
  if (params.unknown_cost == kInscribedInflatedObstacle || params.unknown_cost == kLethalObstacle) {
    throw std::invalid_argument(
        "CostmapBuilder: unknown_cost must be 0..252 (drivable at that cost) or 255 (unknown)");
  }
  // Cells coincide with voxel columns: the origin is a multiple of the resolution.
  const core::Vec2 origin(std::floor(area.min.x() / res) * res,
                          std::floor(area.min.y() / res) * res);
  const int nx = static_cast<int>(std::ceil((area.max.x() - origin.x()) / res - 1e-9));
  const int ny = static_cast<int>(std::ceil((area.max.y() - origin.y()) / res - 1e-9));
  costmap_ = Costmap2D(std::max(nx, 1), std::max(ny, 1), res, origin, kNoInformation);
  z_min_ = area.min.z() - res;
  z_max_ = area.max.z() + res;
  raw_.assign(costmap_.cellCount(), kRawUnknown);
  lethal_.assign(costmap_.cellCount(), 0);
  suspect_.assign(costmap_.cellCount(), 0);
  distance_.assign(costmap_.cellCount(), edt::kInf);
  if (params.track_unseen) {
    costmap_.enableUnseenLayer();
    traversed_.assign(costmap_.cellCount(), 0);
    band_free_.assign(costmap_.cellCount(), 0);
  }
}

CostmapBuilder::Window CostmapBuilder::clampWindow(int x0, int y0, int x1, int y1) const {
  return {std::max(x0, 0), std::max(y0, 0), std::min(x1, costmap_.sizeX() - 1),
          std::min(y1, costmap_.sizeY() - 1)};
}

CostmapBuilder::Window CostmapBuilder::windowOf(const core::Aabb& box, double pad) const {
  const double res = costmap_.resolution();
  const core::Vec2& o = costmap_.origin();
  return clampWindow(static_cast<int>(std::floor((box.min.x() - pad - o.x()) / res)),
                     static_cast<int>(std::floor((box.min.y() - pad - o.y()) / res)),
                     static_cast<int>(std::floor((box.max.x() + pad - o.x()) / res)),
                     static_cast<int>(std::floor((box.max.y() + pad - o.y()) / res)));
}

CostmapBuilder::Window CostmapBuilder::leafCells(double cx, double cy, double h,
                                                 const Window& w) const {
  // Cells of `w` whose centres lie in [c - h, c + h).
  const double res = costmap_.resolution();
  const core::Vec2& o = costmap_.origin();
  return {std::max(w.x0, int(std::ceil((cx - h - o.x()) / res - 0.5 - 1e-6))),
          std::max(w.y0, int(std::ceil((cy - h - o.y()) / res - 0.5 - 1e-6))),
          std::min(w.x1, int(std::ceil((cx + h - o.x()) / res - 0.5 - 1e-6)) - 1),
          std::min(w.y1, int(std::ceil((cy + h - o.y()) / res - 0.5 - 1e-6)) - 1)};
}

std::pair<octomap::point3d, octomap::point3d> CostmapBuilder::bbxOf(const Window& w, double z0,
                                                                    double z1) const {
  // The window's columns, shrunk a little so that leaves of neighbouring cells stay out.
  const double res = costmap_.resolution();
  const core::Vec2& o = costmap_.origin();
  return {octomap::point3d(float(o.x() + w.x0 * res + 1e-4), float(o.y() + w.y0 * res + 1e-4),
                           float(z0)),
          octomap::point3d(float(o.x() + (w.x1 + 1) * res - 1e-4),
                           float(o.y() + (w.y1 + 1) * res - 1e-4), float(z1))};
}

void CostmapBuilder::project(const OccupancyMap& map, const Window& w) {
  if (w.x0 > w.x1 || w.y0 > w.y1) return;
  const int wx = w.x1 - w.x0 + 1, wy = w.y1 - w.y0 + 1;
  const auto& tree = map.tree();
  // Occupied leaves over the window -> (cell, z span), bucketed per cell (counting sort).
  std::vector<std::pair<int, Span>> spans;
  const auto [lo, hi] = bbxOf(w, z_min_, z_max_);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double s = it.getSize(), h = 0.5 * s;
    const double cx = it.getX(), cy = it.getY(), cz = it.getZ();
    const auto [i0, j0, i1, j1] = leafCells(cx, cy, h, w);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        spans.push_back({(j - w.y0) * wx + (i - w.x0), {float(cz - h), float(cz + h)}});
      }
    }
  }
  std::vector<int> start(static_cast<std::size_t>(wx) * wy + 1, 0);
  for (const auto& e : spans)
    ++start[e.first + 1];
  for (std::size_t i = 1; i < start.size(); ++i)
    start[i] += start[i - 1];
  std::vector<Span> sorted(spans.size());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& e : spans)
      sorted[fill[e.first]++] = e.second;
  }
  const float floor_t = float(params_.floor_thickness + 1e-4);
  const float eps = 1e-4f;
  for (int j = w.y0; j <= w.y1; ++j) {
    for (int i = w.x0; i <= w.x1; ++i) {
      const int local = (j - w.y0) * wx + (i - w.x0);
      const std::size_t idx = costmap_.index(i, j);
      Span* b = sorted.data() + start[local];
      Span* e = sorted.data() + start[local + 1];
      if (b == e) {
        raw_[idx] = map.unknownIsFree() ? kRawFree : kRawUnknown;
        const bool ground = map.unknownIsFree() || unknownDrivable();
        costmap_.setElevation(i, j, ground ? float(ground_height_) : kNaN);
        continue;
      }
      std::sort(b, e, [](const Span& a, const Span& c) { return a.z0 < c.z0; });
      // Lowest run.
      float r0 = b->z0, r1 = b->z1;
      Span* p = b + 1;
      while (p != e && p->z0 <= r1 + eps)
        r1 = std::max(r1, (p++)->z1);
      if (r1 - r0 > floor_t) {  // an obstacle or a platform side standing here
        raw_[idx] = kRawLethal;
        const bool on_ground = r0 <= float(ground_height_ + params_.floor_thickness);
        costmap_.setElevation(i, j, on_ground ? float(ground_height_) : r0);
        continue;
      }
      costmap_.setElevation(i, j, r1);
      const float band_lo = r1 + float(params_.band_min), band_hi = r1 + float(params_.band_max);
      bool hit = false;
      for (; p != e && !hit; ++p)
        hit = p->z1 > band_lo + eps && p->z0 < band_hi - eps;
      raw_[idx] = hit ? kRawLethal : kRawFree;
    }
  }
  if (params_.track_unseen) scanBandFree(map, w);
}

std::uint8_t CostmapBuilder::baseCost(std::size_t idx, double d) const {
  std::uint8_t c = inflationCost(d, params_);
  if (raw_[idx] == kRawUnknown && d > 0.0)
    c = unknownDrivable() ? std::max(c, params_.unknown_cost) : kNoInformation;
  return c;
}

void CostmapBuilder::scanBandFree(const OccupancyMap& map, const Window& w) {
  if (w.x0 > w.x1 || w.y0 > w.y1) return;
  for (int j = w.y0; j <= w.y1; ++j) {
    for (int i = w.x0; i <= w.x1; ++i)
      band_free_[costmap_.index(i, j)] = 0;
  }
  // Unknown columns are assumed at the ground height: their band is the one over it.
  const double z_lo = ground_height_ + params_.band_min, z_hi = ground_height_ + params_.band_max;
  const auto& tree = map.tree();
  const auto [lo, hi] = bbxOf(w, z_lo, z_hi);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize(), cx = it.getX(), cy = it.getY();
    const auto [i0, j0, i1, j1] = leafCells(cx, cy, h, w);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i)
        band_free_[costmap_.index(i, j)] = 1;
    }
  }
}

void CostmapBuilder::observe(const Window& w) {
  // Called right after inflate() wrote this window's costs: unseen cells only need raising.
  for (int j = w.y0; j <= w.y1; ++j) {
    for (int i = w.x0; i <= w.x1; ++i) {
      const std::size_t idx = costmap_.index(i, j);
      const bool unseen = raw_[idx] == kRawUnknown && traversed_[idx] == 0 &&
                          band_free_[idx] == 0 && distance_[idx] < float(params_.unseen_shadow);
      costmap_.setUnseen(i, j, unseen);
      std::uint8_t& c = costmap_.data()[idx];
      if (unseen && c < kInscribedInflatedObstacle) c = std::max(c, params_.unseen_cost);
    }
  }
}

void CostmapBuilder::clearUnseenCell(int i, int j) {
  if (!costmap_.unseen(i, j)) return;
  costmap_.setUnseen(i, j, false);
  // Back to the cost projection and inflation gave it (distance_ saturates beyond the
  // inflation radius, where the cost is 0 either way).
  const std::size_t idx = costmap_.index(i, j);
  costmap_.data()[idx] = baseCost(idx, distance_[idx]);
}

bool CostmapBuilder::markTraversed(const core::Pose2& pose, const robot::BoxSize& footprint,
                                   double shrink) {
  if (!params_.track_unseen) return false;
  const double hl = 0.5 * footprint.length - shrink, hw = 0.5 * footprint.width - shrink;
  if (!(hl > 0.0 && hw > 0.0) || !std::isfinite(pose.x) || !std::isfinite(pose.y) ||
      !std::isfinite(pose.yaw)) {
    return false;
  }
  bool changed = false;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double reach = std::hypot(hl, hw);
  const core::Aabb box{{pose.x - reach, pose.y - reach, 0.0},
                       {pose.x + reach, pose.y + reach, 0.0}};
  const Window w = windowOf(box, 0.0);
  for (int j = w.y0; j <= w.y1; ++j) {
    for (int i = w.x0; i <= w.x1; ++i) {
      const core::Vec2 p = costmap_.mapToWorld(i, j) - pose.xy();
      if (std::abs(c * p.x() + s * p.y()) > hl || std::abs(-s * p.x() + c * p.y()) > hw) continue;
      std::uint8_t& t = traversed_[costmap_.index(i, j)];
      changed = changed || t == 0;
      t = 1;
      clearUnseenCell(i, j);
    }
  }
  return changed;
}

void CostmapBuilder::applySteps(const Window& w) {
  const float max_step = float(params_.max_step);
  // Drivable unknown cells are assumed ground: a known platform edge next to them is a drop-off.
  const bool unknown_floor = unknownDrivable();
  const auto floor = [&](std::size_t k) {
    return raw_[k] == kRawFree || (unknown_floor && raw_[k] == kRawUnknown);
  };
  for (int j = w.y0; j <= w.y1; ++j) {
    for (int i = w.x0; i <= w.x1; ++i) {
      const std::size_t idx = costmap_.index(i, j);
      bool lethal = raw_[idx] == kRawLethal;
      if (!lethal && floor(idx)) {
        const float z = costmap_.elevation(i, j);
        const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
        for (const auto& n : nb) {
          if (!costmap_.inBounds(n[0], n[1])) continue;
          const std::size_t k = costmap_.index(n[0], n[1]);
          if (!floor(k)) continue;
          if (std::abs(costmap_.elevation(n[0], n[1]) - z) > max_step) lethal = true;
        }
      }
      lethal_[idx] = lethal ? 1 : 0;
    }
  }
}

int CostmapBuilder::padCells() const {
  const double reach = std::isfinite(params_.distance_max)
                           ? std::max(params_.inflation_radius, params_.distance_max)
                           : params_.inflation_radius;
  return static_cast<int>(std::ceil(reach / costmap_.resolution())) + 1 + extensionCells();
}

int CostmapBuilder::extensionCells() const {
  if (!(params_.unknown_obstacle_extension > 0.0)) return 0;
  return static_cast<int>(std::ceil(params_.unknown_obstacle_extension / costmap_.resolution())) +
         1;
}

// Squared distance (in cells) of every cell of `w` to the nearest cell of `w` with seed(idx).
template <typename Seed>
static std::vector<float> squaredDistances(const Costmap2D& cm, int x0, int y0, int x1, int y1,
                                           Seed seed) {
  const int wx = x1 - x0 + 1, wy = y1 - y0 + 1;
  std::vector<float> d2(static_cast<std::size_t>(wx) * wy);
  for (int j = 0; j < wy; ++j) {
    for (int i = 0; i < wx; ++i) {
      d2[std::size_t(j) * wx + i] = seed(cm.index(x0 + i, y0 + j)) ? 0.0f : edt::kInf;
    }
  }
  edt::Scratch scratch(static_cast<std::size_t>(std::max(wx, wy)));
  for (int j = 0; j < wy; ++j)
    edt::pass1d(d2.data() + std::size_t(j) * wx, wx, 1, scratch);
  for (int i = 0; i < wx; ++i)
    edt::pass1d(d2.data() + i, wy, wx, scratch);
  return d2;
}

void CostmapBuilder::inflate(const Window& write) {
  if (write.x0 > write.x1 || write.y0 > write.y1) return;
  const double res = costmap_.resolution();
  const int pad = padCells();
  const Window src = clampWindow(write.x0 - pad, write.y0 - pad, write.x1 + pad, write.y1 + pad);
  const int wx = src.x1 - src.x0 + 1;
  // Unknown cells near a known obstacle count as obstacle (the wall may go on where it has not
  // been seen): found from the distances to known obstacles over a window one extension wider.
  const int ext = extensionCells();
  if (ext > 0) {
    const Window e = clampWindow(src.x0 - ext, src.y0 - ext, src.x1 + ext, src.y1 + ext);
    const int ex = e.x1 - e.x0 + 1;
    const auto d2 = squaredDistances(costmap_, e.x0, e.y0, e.x1, e.y1,
                                     [&](std::size_t k) { return lethal_[k] == 1; });
    const float lim = float(params_.unknown_obstacle_extension / res);
    for (int j = src.y0; j <= src.y1; ++j) {
      for (int i = src.x0; i <= src.x1; ++i) {
        const std::size_t idx = costmap_.index(i, j);
        const float v = d2[std::size_t(j - e.y0) * ex + (i - e.x0)];
        // A column the robot stood on is no unseen wall.
        const bool stood = !traversed_.empty() && traversed_[idx] != 0;
        suspect_[idx] = raw_[idx] == kRawUnknown && lethal_[idx] == 0 && v != edt::kInf &&
                        std::sqrt(v) <= lim + 1e-4f && !stood;
      }
    }
  }
  const auto d2 = squaredDistances(costmap_, src.x0, src.y0, src.x1, src.y1, [&](std::size_t k) {
    return lethal_[k] == 1 || (ext > 0 && suspect_[k]);
  });
  for (int j = write.y0; j <= write.y1; ++j) {
    for (int i = write.x0; i <= write.x1; ++i) {
      const float v = d2[std::size_t(j - src.y0) * wx + (i - src.x0)];
      const double d = v == edt::kInf ? edt::kInf : std::sqrt(double(v)) * res;
      const std::size_t idx = costmap_.index(i, j);
      distance_[idx] = float(std::min(d, params_.distance_max));
      costmap_.data()[idx] = baseCost(idx, d);
    }
  }
}

void CostmapBuilder::build(const OccupancyMap& map) {
  const Window all{0, 0, costmap_.sizeX() - 1, costmap_.sizeY() - 1};
  project(map, all);
  applySteps(all);
  inflate(all);
  if (params_.track_unseen) observe(all);
}

void CostmapBuilder::update(const OccupancyMap& map, const core::Aabb& touched) {
  const double res = costmap_.resolution();
  const Window p = windowOf(touched, res);
  if (p.x0 > p.x1 || p.y0 > p.y1) return;
  project(map, p);
  const Window s = clampWindow(p.x0 - 1, p.y0 - 1, p.x1 + 1, p.y1 + 1);
  applySteps(s);
  const int pad = padCells();
  const Window inflated = clampWindow(s.x0 - pad, s.y0 - pad, s.x1 + pad, s.y1 + pad);
  inflate(inflated);
  if (params_.track_unseen) observe(inflated);  // obstacle distances changed there
}

std::size_t CostmapBuilder::lethalCells() const {
  return static_cast<std::size_t>(std::count(lethal_.begin(), lethal_.end(), 1));
}

Costmap2D buildCostmap(const OccupancyMap& map, const core::Aabb& area, double ground_height,
                       const CostmapParams& params) {
  CostmapBuilder b(area, ground_height, params);
  b.build(map);
  return b.costmap();
}

core::Aabb touchedRegion(const PointCloud& points, const core::Vec3& sensor_origin) {
  core::Aabb box{sensor_origin, sensor_origin};
  for (const auto& p : points) {
    box.min = box.min.cwiseMin(p.cast<double>());
    box.max = box.max.cwiseMax(p.cast<double>());
  }
  return box;
}

}  // namespace morphnav::mapping
