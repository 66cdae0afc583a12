#include "mapping/costmap_2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace morphnav::mapping {

Costmap2D::Costmap2D(int size_x, int size_y, double resolution, const core::Vec2& origin,
                     std::uint8_t default_cost)
    : size_x_(size_x), size_y_(size_y), resolution_(resolution), origin_(origin) {
  if (size_x <= 0 || size_y <= 0 || !(resolution > 0.0)) {
    throw std::invalid_argument("Costmap2D: sizes and resolution must be positive");
  }
  costs_.assign(static_cast<std::size_t>(size_x) * static_cast<std::size_t>(size_y), default_cost);
  elevation_.assign(costs_.size(), std::numeric_limits<float>::quiet_NaN());
}

bool Costmap2D::worldToMap(double wx, double wy, int& mx, int& my) const {
  const double fx = (wx - origin_.x()) / resolution_;
  const double fy = (wy - origin_.y()) / resolution_;
  if (!(fx >= 0.0) || !(fy >= 0.0)) return false;  // also rejects NaN
  if (fx >= size_x_ || fy >= size_y_) return false;
  mx = static_cast<int>(fx);
  my = static_cast<int>(fy);
  return true;
}

void Costmap2D::fill(std::uint8_t c) {
  std::fill(costs_.begin(), costs_.end(), c);
}

}  // namespace morphnav::mapping
