#pragma once
// How closely a flight followed its plan, measured on ground truth: the figures the planner's air
// clearance has to budget for (planning/README.md, "Air clearance budget").

#include <optional>
#include <vector>

#include "mission/executive.hpp"
#include "sim/vehicle.hpp"
#include "world/world.hpp"

namespace morphnav::stack {

struct FlightTracking {
  int samples = 0;  ///< airborne samples (one per executive tick)
  /// Distance of the true position from the flight path the set-points follow, from one command
  /// latency after the flight's first set-point (before that the autopilot still flies its own
  /// take-off) until LAND, and from the vertical below the hand-over point while landing, m.
  double max_path_deviation_m = 0.0;
  double rms_path_deviation_m = 0.0;
  int path_samples = 0;
  /// Largest height above the flight path's first point (the take-off altitude) before the
  /// first set-point acts: the autopilot's own take-off overshoot, m.
  double takeoff_overshoot_m = 0.0;
  /// Per touchdown after a flight leg: x-y distance of the true position from the leg's landing
  /// spot, m.
  std::vector<double> landing_errors_m;
  /// Smallest horizontal gap between the airframe box (at its true yaw) and any solid while
  /// airborne, m, to 1 cm and capped at kClearanceCap; a lower bound (the box is grown in x-y,
  /// which reaches further than a disc at its corners). nullopt: never airborne.
  std::optional<double> min_horizontal_clearance_m;
  double maxLandingError() const;

  static constexpr double kClearanceCap = 1.0;
};

class FlightTrackingMeter {
 public:
  /// One sample (at time t, s) of the vehicle against the executive's plan; call once per
  /// executive tick.
  void sample(double t, const world::World& world, const sim::Vehicle& vehicle,
              const mission::Executive& exec);
  const FlightTracking& result() const { return out_; }

 private:
  FlightTracking out_;
  bool was_airborne_ = false;
  double sum_sq_ = 0.0;
  std::optional<double> flying_since_;
};

/// The horizontal gap (m, 1 cm resolution, at most `cap`) between an oriented box and the
/// world's solids: the largest x-y growth of the box that still collides with nothing.
double horizontalClearance(const world::World& world, const core::Vec3& center,
                           const core::Vec3& half_extents, double yaw, double cap);

}  // namespace morphnav::stack
