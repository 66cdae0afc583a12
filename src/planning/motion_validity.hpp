#pragma once
// State validity and motion validation for the two locomotion modes (the OMPL split: planners
// ask these, never the maps directly).
//   ground: a point is valid on a drivable surface cell the robot centre may occupy (costmap
//           cost < 253); a segment is valid when every costmap cell it crosses is (exact cell
//           traversal) and both ends lie on the same surface.
//   air:    a point is valid when a sphere of the UAS radius around it is clear in the 3D
//           distance field; a segment when that sphere swept along it is.
//   landing spot: a ground point where the UAS can land and take off vertically: on a surface,
//           and at least the UAS radius from any obstacle of the costmap's height band.

#include <algorithm>

#include "core/geometry.hpp"
#include "mapping/costmap_builder.hpp"
#include "mapping/distance_field.hpp"
#include "mapping/drivable_surfaces.hpp"
#include "mapping/sphere_clearance.hpp"
#include "planning/grid_astar.hpp"

namespace morphnav::planning {

class GroundMotionValidator {
 public:
  GroundMotionValidator(const mapping::CostmapBuilder& costmap,
                        const mapping::DrivableSurfaces& surfaces);
  /// Surface id under p, or -1 when the robot centre may not be there.
  int surfaceOf(const core::Vec3& p) const;
  bool stateValid(const core::Vec3& p) const { return surfaceOf(p) >= 0; }
  bool motionValid(const core::Vec3& a, const core::Vec3& b) const;
  /// Horizontal distance from p to the nearest obstacle cell of the costmap, m.
  double obstacleDistance(const core::Vec3& p) const;
  const mapping::Costmap2D& costmap() const { return costmap_->costmap(); }
  const mapping::DrivableSurfaces& surfaces() const { return *surfaces_; }

 private:
  const mapping::CostmapBuilder* costmap_;
  const mapping::DrivableSurfaces* surfaces_;
  GridAStar cells_;  // traversability rule shared with the grid planner
};

class AirMotionValidator {
 public:
  /// Also builds the field's SphereClearance for the UAS radius (1-6 ms on the built-in
  /// scenarios, see mapping/sphere_clearance.hpp).
  AirMotionValidator(const mapping::DistanceField& field, double radius);
  bool stateValid(const core::Vec3& p) const { return field_->distance(p) >= radius_; }
  /// DistanceField::segmentClear, with the voxel verdict of clearance() (clear, or blocked)
  /// tried between the block test and the trace (the same answers). Symmetric: sphere tracing
  /// samples depend on the direction, so both directions trace the segment from the same end
  /// (otherwise a->b and b->a could disagree near the threshold).
  bool motionValid(const core::Vec3& a, const core::Vec3& b) const {
    const bool swap = fromSecond(a, b);
    const core::Vec3 &p = swap ? b : a, &q = swap ? a : b;
    if (field_->blocksClear(p, q, radius_)) return true;
    switch (clearance_.voxelsVerdict(p, q)) {
      case mapping::SphereClearance::Verdict::kClear:
        return true;
      case mapping::SphereClearance::Verdict::kBlocked:
        return false;
      case mapping::SphereClearance::Verdict::kUnknown:
        break;
    }
    return field_->traceClear(p, q, radius_);
  }
  /// motionValid() by the sphere trace alone, for callers whose own certificates (e.g. those
  /// of clearance()) already failed on the segment: the same answer, no repeated traversals.
  bool motionValidTraced(const core::Vec3& a, const core::Vec3& b) const {
    return fromSecond(a, b) ? field_->traceClear(b, a, radius_) : field_->traceClear(a, b, radius_);
  }
  double radius() const { return radius_; }
  const mapping::DistanceField& field() const { return *field_; }
  /// Certificates for motionValid() at the UAS radius (clear voxels and boxes).
  const mapping::SphereClearance& clearance() const { return clearance_; }

 private:
  // The trace runs from the lexicographically smaller end.
  static bool fromSecond(const core::Vec3& a, const core::Vec3& b) {
    return std::lexicographical_compare(b.data(), b.data() + 3, a.data(), a.data() + 3);
  }

  const mapping::DistanceField* field_;
  double radius_;
  mapping::SphereClearance clearance_;
};

}  // namespace morphnav::planning
