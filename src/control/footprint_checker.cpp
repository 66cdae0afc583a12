#include "control/footprint_checker.hpp"

#include "mapping/costmap_builder.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace morphnav::control {

std::uint8_t inflationCostAt(double distance, double inscribed_radius, double inflation_radius,
                             double decay) {
  mapping::CostmapParams p;  // the costmap's own inflation function, not a copy of it
  p.inscribed_radius = inscribed_radius;
  p.inflation_radius = inflation_radius;
  p.cost_scaling = decay;
  return mapping::inflationCost(distance, p);
}

FootprintChecker::FootprintChecker(const robot::BoxSize& footprint, double resolution,
                                   std::optional<InflationShape> inflation)
    : footprint_(footprint), resolution_(resolution), circumscribed_cost_(0) {
  cells_.resize(kHeadings);
  const double hl = 0.5 * footprint.length, hw = 0.5 * footprint.width;
  const int r = static_cast<int>(std::ceil(footprint.circumscribedRadius() / resolution)) + 1;
  for (int h = 0; h < kHeadings; ++h) {
    const double yaw = 2.0 * core::kPi * h / kHeadings;
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        // A cell belongs to the footprint when any part of it may overlap the rectangle:
        // test the cell centre against the rectangle grown by half a cell diagonal.
        const double px = dx * resolution, py = dy * resolution;
        const double lx = c * px + s * py, ly = -s * px + c * py;
        const double grow = 0.5 * resolution * std::sqrt(2.0);
        if (std::abs(lx) <= hl + grow && std::abs(ly) <= hw + grow) cells_[h].push_back({dx, dy});
      }
    }
  }
  for (const auto& cells : cells_) {
    for (const auto& [dx, dy] : cells)
      reach_cells_ = std::max({reach_cells_, std::abs(dx), std::abs(dy)});
  }
  const int side = 2 * reach_cells_ + 1;
  turn_cells_.assign(std::size_t(side) * side, 0);
  for (const auto& cells : cells_) {
    for (const auto& [dx, dy] : cells)
      turn_cells_[std::size_t(dy + reach_cells_) * side + (dx + reach_cells_)] = 1;
  }
  if (inflation) {
    // Inflation measures cell-centre distances, so a lethal footprint cell at offset (dx, dy)
    // gives the centre cell at least the cost at hypot(dx, dy) * resolution.
    double reach = 0.0;
    for (const auto& cells : cells_) {
      for (const auto& [dx, dy] : cells)
        reach = std::max(reach, std::hypot(dx, dy) * resolution);
    }
    circumscribed_cost_ = inflationCostAt(reach, inflation->inscribed_radius,
                                          inflation->inflation_radius, inflation->decay);
  }
}

FootprintCost FootprintChecker::check(const mapping::Costmap2D& map, const core::Pose2& pose,
                                      bool allow_unknown) const {
  FootprintCost out;
  int mx = 0, my = 0;
  if (!map.worldToMap(pose.x, pose.y, mx, my)) {
    out.collision = true;
    out.center_cost = mapping::kNoInformation;
    return out;
  }
  out.center_cost = map.cost(mx, my);
  if (out.center_cost == mapping::kNoInformation) {
    out.collision = !allow_unknown;
    return out;
  }
  if (out.center_cost >= mapping::kInscribedInflatedObstacle) {
    out.collision = true;
    return out;
  }
  // Shortcut, unless the footprint may stick out of the map (off-map counts as collision).
  const bool inside = mx >= reach_cells_ && my >= reach_cells_ && mx < map.sizeX() - reach_cells_ &&
                      my < map.sizeY() - reach_cells_;
  if (inside && circumscribed_cost_ > 0 && out.center_cost < circumscribed_cost_) return out;
  for (const auto& [dx, dy] : cells_[headingBin(pose.yaw)]) {
    const int qx = mx + dx, qy = my + dy;
    if (!map.inBounds(qx, qy)) {
      out.collision = true;
      return out;
    }
    if (map.cost(qx, qy) == mapping::kLethalObstacle) {
      out.collision = true;
      return out;
    }
  }
  return out;
}

int FootprintChecker::headingBin(double yaw) const {
  yaw = std::fmod(yaw, 2.0 * core::kPi);
  if (yaw < 0) yaw += 2.0 * core::kPi;
  return static_cast<int>(std::lround(yaw / (2.0 * core::kPi) * kHeadings)) % kHeadings;
}

bool FootprintChecker::entersUnseen(const mapping::Costmap2D& map, const core::Pose2& pose,
                                    const core::Vec2& standing) const {
  if (!map.tracksUnseen()) return false;
  int mx = 0, my = 0, sx = 0, sy = 0;
  if (!map.worldToMap(pose.x, pose.y, mx, my)) return false;  // check() calls that a collision
  const bool standing_in = map.worldToMap(standing.x(), standing.y(), sx, sy);
  const int side = 2 * reach_cells_ + 1;
  for (const auto& [dx, dy] : cells_[headingBin(pose.yaw)]) {
    const int qx = mx + dx, qy = my + dy;
    if (!map.inBounds(qx, qy) || !map.unseen(qx, qy)) continue;
    const int ox = qx - sx, oy = qy - sy;
    if (standing_in && std::abs(ox) <= reach_cells_ && std::abs(oy) <= reach_cells_ &&
        turn_cells_[std::size_t(oy + reach_cells_) * side + (ox + reach_cells_)]) {
      continue;
    }
    return true;
  }
  return false;
}

bool FootprintChecker::unseenWithin(const mapping::Costmap2D& map, const core::Vec2& at,
                                    double radius) {
  if (!map.tracksUnseen()) return false;
  const double res = map.resolution();
  const int x0 = std::max(0, int(std::floor((at.x() - radius - map.origin().x()) / res)));
  const int y0 = std::max(0, int(std::floor((at.y() - radius - map.origin().y()) / res)));
  const int x1 =
      std::min(map.sizeX() - 1, int(std::floor((at.x() + radius - map.origin().x()) / res)));
  const int y1 =
      std::min(map.sizeY() - 1, int(std::floor((at.y() + radius - map.origin().y()) / res)));
  for (int j = y0; j <= y1; ++j) {
    for (int i = x0; i <= x1; ++i) {
      if (map.unseen(i, j)) return true;
    }
  }
  return false;
}

}  // namespace morphnav::control
