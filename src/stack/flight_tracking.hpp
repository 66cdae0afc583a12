#pragma once
// How closely a flight followed its plan, measured on ground truth: the figures the planner's air
// clearance has to budget for (planning/README.md, "Air clearance budget").

#include <optional>
#include <vector>

#include "mission/executive.hpp"
#include "sim/vehicle.hpp"
#include "world/world.hpp"

namespace morphnav::stack {

/// One flight, from the first set-point to the touchdown.
struct FlightRecord {
  double start_s = 0.0;  ///< the flying state entered
  double max_path_deviation_m = 0.0, rms_path_deviation_m = 0.0;
  int path_samples = 0;
  double takeoff_overshoot_m = 0.0;
  /// Past the hand-over point along the final approach once within 5 cm of it (overshoot at the
  /// end of the flight path), m; 0 when it never came back from beyond.
  double end_overshoot_m = 0.0;
  /// Peak to peak of the height and the heading from within 5 cm of the hand-over point until
  /// LAND is sent (the hold after settling), m and rad.
  double hold_z_pp_m = 0.0, hold_yaw_pp_rad = 0.0;
  std::optional<double> landing_error_m;  ///< x-y, touchdown to the planned spot
};

struct FlightTracking {
  std::vector<FlightRecord> flights;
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
  double sum_sq_ = 0.0, flight_sum_sq_ = 0.0;
  std::optional<double> flying_since_;
  bool holding_ = false;  // within 5 cm of the hand-over point, LAND not yet sent
  double z_min_ = 0.0, z_max_ = 0.0, yaw_min_ = 0.0, yaw_max_ = 0.0;
};

/// The horizontal gap (m, 1 cm resolution, at most `cap`) between an oriented box and the
/// world's solids: the largest x-y growth of the box that still collides with nothing.
double horizontalClearance(const world::World& world, const core::Vec3& center,
                           const core::Vec3& half_extents, double yaw, double cap);

}  // namespace morphnav::stack
