#include "planning/motion_validity.hpp"

#include <algorithm>
#include <cmath>

#include "planning/grid_path_smoother.hpp"

namespace morphnav::planning {

GroundMotionValidator::GroundMotionValidator(const mapping::CostmapBuilder& costmap,
                                             const mapping::DrivableSurfaces& surfaces)
    : costmap_(&costmap), surfaces_(&surfaces) {}

int GroundMotionValidator::surfaceOf(const core::Vec3& p) const {
  const auto& map = costmap_->costmap();
  int mx = 0, my = 0;
  if (!map.worldToMap(p.x(), p.y(), mx, my) || !cells_.traversable(map.cost(mx, my))) return -1;
  return surfaces_->surfaceAt(p.x(), p.y());
}

bool GroundMotionValidator::motionValid(const core::Vec3& a, const core::Vec3& b) const {
  const int sa = surfaceOf(a);
  if (sa < 0 || sa != surfaceOf(b)) return false;
  // Traverse from the same end in both directions (exact corner cases are order-dependent).
  const bool swap = std::lexicographical_compare(b.data(), b.data() + 2, a.data(), a.data() + 2);
  const core::Vec2 p = swap ? b.head<2>() : a.head<2>(), q = swap ? a.head<2>() : b.head<2>();
  return std::isfinite(segmentCost(cells_, costmap_->costmap(), p, q));
}

double GroundMotionValidator::obstacleDistance(const core::Vec3& p) const {
  const auto& map = costmap_->costmap();
  int mx = 0, my = 0;
  if (!map.worldToMap(p.x(), p.y(), mx, my)) return 0.0;
  return costmap_->obstacleDistance()[map.index(mx, my)];
}

AirMotionValidator::AirMotionValidator(const mapping::DistanceField& field, double radius)
    : field_(&field), radius_(radius), clearance_(field, radius) {}

}  // namespace morphnav::planning
