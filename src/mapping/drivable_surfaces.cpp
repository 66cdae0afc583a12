#include "mapping/drivable_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/portable_random.hpp"

namespace morphnav::mapping {

DrivableSurfaces::DrivableSurfaces(const Costmap2D& cm, const std::vector<float>& dist,
                                   double min_clearance, double max_step)
    : size_x_(cm.sizeX()), size_y_(cm.sizeY()), resolution_(cm.resolution()), origin_(cm.origin()) {
  if (dist.size() != cm.cellCount()) {
    throw std::invalid_argument("DrivableSurfaces: distance field does not match the costmap");
  }
  const std::size_t n = cm.cellCount();
  elevation_.assign(cm.elevationData(), cm.elevationData() + n);
  std::vector<int> comp(n, -1);
  const auto usable = [&](std::size_t i) {
    return cm.data()[i] < kInscribedInflatedObstacle && std::isfinite(elevation_[i]);
  };
  std::vector<DrivableSurface> found;
  std::vector<int> stack;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (comp[seed] >= 0 || !usable(seed)) continue;
    DrivableSurface s;
    const int id = static_cast<int>(found.size());
    comp[seed] = id;
    stack.assign(1, static_cast<int>(seed));
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      s.cells.push_back(c);
      s.max_clearance = std::max(s.max_clearance, double(dist[c]));
      const int mx = c % size_x_, my = c / size_x_;
      const int nb[4][2] = {{mx - 1, my}, {mx + 1, my}, {mx, my - 1}, {mx, my + 1}};
      for (const auto& q : nb) {
        if (!cm.inBounds(q[0], q[1])) continue;
        const int k = static_cast<int>(cm.index(q[0], q[1]));
        if (comp[k] >= 0 || !usable(k)) continue;
        if (std::abs(elevation_[k] - elevation_[c]) > max_step) continue;
        comp[k] = id;
        stack.push_back(k);
      }
    }
    found.push_back(std::move(s));
  }
  // Keep the wide ones; order by area.
  std::vector<int> order;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (found[i].max_clearance >= min_clearance) order.push_back(static_cast<int>(i));
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return found[a].cells.size() > found[b].cells.size(); });
  label_.assign(n, -1);
  for (int old : order) {
    DrivableSurface s = std::move(found[old]);
    s.id = static_cast<int>(surfaces_.size());
    std::sort(s.cells.begin(), s.cells.end());
    std::vector<float> z;
    z.reserve(s.cells.size());
    core::Vec2 lo = core::Vec2::Constant(1e18), hi = core::Vec2::Constant(-1e18);
    for (int c : s.cells) {
      label_[c] = s.id;
      z.push_back(elevation_[c]);
      const core::Vec2 p = cm.mapToWorld(c % size_x_, c / size_x_);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    s.height = z[z.size() / 2];
    s.area_m2 = double(s.cells.size()) * resolution_ * resolution_;
    s.min_xy = lo;
    s.max_xy = hi;
    surfaces_.push_back(std::move(s));
  }
}

DrivableSurfaces DrivableSurfaces::extract(const CostmapBuilder& b, double min_clearance) {
  const CostmapParams& p = b.params();
  if (min_clearance < 0.0) min_clearance = 2.0 * p.inscribed_radius;
  return DrivableSurfaces(b.costmap(), b.obstacleDistance(), min_clearance, p.max_step);
}

int DrivableSurfaces::surfaceAt(double x, double y) const {
  const double fx = (x - origin_.x()) / resolution_, fy = (y - origin_.y()) / resolution_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < size_x_ && fy < size_y_)) return -1;
  return label_[static_cast<std::size_t>(fy) * size_x_ + static_cast<std::size_t>(fx)];
}

core::Vec3 DrivableSurfaces::pointIn(int cell, std::mt19937_64& rng) const {
  const int mx = cell % size_x_, my = cell / size_x_;
  // Jitter inside the cell, staying off its far edges so the point maps back to this cell.
  const double x = origin_.x() + (mx + 0.001 + 0.998 * core::uniformUnit(rng)) * resolution_;
  const double y = origin_.y() + (my + 0.001 + 0.998 * core::uniformUnit(rng)) * resolution_;
  return {x, y, double(elevation_[cell])};
}

core::Vec3 DrivableSurfaces::sample(int surface, std::mt19937_64& rng) const {
  if (surface < 0 || surface >= static_cast<int>(surfaces_.size())) {
    throw std::out_of_range("DrivableSurfaces::sample: no surface " + std::to_string(surface));
  }
  const auto& cells = surfaces_[surface].cells;
  return pointIn(cells[core::uniformIndex(rng, cells.size())], rng);
}

core::Vec3 DrivableSurfaces::sampleAny(std::mt19937_64& rng, int* id) const {
  std::size_t total = 0;
  for (const auto& s : surfaces_)
    total += s.cells.size();
  if (total == 0) throw std::out_of_range("DrivableSurfaces::sampleAny: no surface");
  std::size_t k = core::uniformIndex(rng, total);
  for (const auto& s : surfaces_) {
    if (k < s.cells.size()) {
      if (id) *id = s.id;
      return pointIn(s.cells[k], rng);
    }
    k -= s.cells.size();
  }
  return {};  // unreachable
}

double DrivableSurfaces::totalArea() const {
  double a = 0.0;
  for (const auto& s : surfaces_)
    a += s.area_m2;
  return a;
}

}  // namespace morphnav::mapping
