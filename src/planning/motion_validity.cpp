#include "planning/motion_validity.hpp"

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
  return std::isfinite(segmentCost(cells_, costmap_->costmap(), a.head<2>(), b.head<2>()));
}

double GroundMotionValidator::obstacleDistance(const core::Vec3& p) const {
  const auto& map = costmap_->costmap();
  int mx = 0, my = 0;
  if (!map.worldToMap(p.x(), p.y(), mx, my)) return 0.0;
  return costmap_->obstacleDistance()[map.index(mx, my)];
}

AirMotionValidator::AirMotionValidator(const mapping::DistanceField& field, double radius)
    : field_(&field), radius_(radius) {}

}  // namespace morphnav::planning
