#pragma once
// A multi-modal plan: an ordered list of segments (drive, morph, fly, morph, drive, ...) with
// waypoints, lengths and the energy of each, and totals per mode.

#include <string>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"
#include "robot/energy_model.hpp"
#include "robot/locomotion_mode.hpp"

namespace morphnav::planning {

enum class SegmentMode { kGround, kAir, kTransition };
/// "ground", "air", "transition" (the words of the plan JSON).
std::string_view segmentModeWord(SegmentMode m);

struct PlanSegment {
  SegmentMode mode = SegmentMode::kGround;
  std::vector<core::Vec3> waypoints;  ///< transitions: the single point where the robot morphs
  double length_m = 0.0;
  double energy_j = 0.0;
  robot::LocomotionMode morph_to = robot::LocomotionMode::kGround;  ///< transitions only
};

struct MultiModalPlan {
  bool feasible = false;
  std::string reason;  ///< why not, when infeasible
  std::vector<PlanSegment> segments;
  double energy_ground_j = 0.0;
  double energy_air_j = 0.0;
  double energy_transition_j = 0.0;
  int transitions = 0;
  std::size_t expansions = 0;
  double plan_time_ms = 0.0;

  double energyTotal() const { return energy_ground_j + energy_air_j + energy_transition_j; }
  /// Sums the per-mode totals and counts transitions from the segments.
  void computeTotals();
};

/// Length of a polyline, m.
double polylineLength(const std::vector<core::Vec3>& pts);
/// Energy of driving (air = false: C_g per leg) or flying (C_f per leg) a polyline, J.
double polylineEnergy(const robot::EnergyModel& e, const std::vector<core::Vec3>& pts, bool air);

}  // namespace morphnav::planning
