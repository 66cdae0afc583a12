#include "planning/multimodal_plan.hpp"

namespace morphnav::planning {

std::string_view segmentModeWord(SegmentMode m) {
  switch (m) {
    case SegmentMode::kGround:
      return "ground";
    case SegmentMode::kAir:
      return "air";
    case SegmentMode::kTransition:
      return "transition";
  }
  return "unknown";
}

void MultiModalPlan::computeTotals() {
  energy_ground_j = energy_air_j = energy_transition_j = 0.0;
  transitions = 0;
  for (const auto& s : segments) {
    switch (s.mode) {
      case SegmentMode::kGround:
        energy_ground_j += s.energy_j;
        break;
      case SegmentMode::kAir:
        energy_air_j += s.energy_j;
        break;
      case SegmentMode::kTransition:
        energy_transition_j += s.energy_j;
        ++transitions;
        break;
    }
  }
}

double polylineLength(const std::vector<core::Vec3>& pts) {
  double l = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    l += (pts[i] - pts[i - 1]).norm();
  return l;
}

double polylineEnergy(const robot::EnergyModel& e, const std::vector<core::Vec3>& pts, bool air) {
  double sum = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    sum += air ? e.flyingEdgeCost(pts[i - 1], pts[i]) : e.groundEdgeCost(pts[i - 1], pts[i]);
  }
  return sum;
}

}  // namespace morphnav::planning
