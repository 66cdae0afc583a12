#pragma once
// Vocabulary of the mission executive: states, policies, the transition log and the report.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"

namespace morphnav::mission {

enum class State {
  kIdle,
  kPlanning,
  kDriving,
  kMorphingToUas,
  kArming,  ///< GUIDED, then arm
  kTakingOff,
  kFlying,
  kLanding,
  kDisarming,
  kMorphingToUgv,
  kHolding,
  kDone,
  kAborted,
};
std::string_view stateName(State s);

enum class Policy { kGroundFirst, kEnergyOptimal };
std::string_view policyName(Policy p);  ///< "ground-first", "energy-optimal"
std::optional<Policy> parsePolicy(std::string_view text);

/// How the executive streams flight set-points.
enum class FlightFollower {
  /// A jerk-limited trajectory through the flight path (control::FlightTrajectory), streamed as
  /// position + velocity + acceleration, compensated for the autopilot's loop delays.
  kTrajectory,
  /// Position only: a carrot walking the path at each segment's speed (the former follower).
  kCarrot,
};
std::string_view flightFollowerName(FlightFollower f);  ///< "trajectory", "carrot"
std::optional<FlightFollower> parseFlightFollower(std::string_view text);

struct Transition {
  double time_s = 0.0;
  State from = State::kIdle;
  State to = State::kIdle;
  std::string reason;
};

/// What happened while the robot worked towards one goal.
struct GoalReport {
  std::string name;
  core::Vec3 position = core::Vec3::Zero();
  bool reached = false;
  std::vector<std::string> modes;  ///< "ground" | "air" | "transition", in order, no repeats
  double distance_ground_m = 0.0, distance_air_m = 0.0;
  double predicted_ground_j = 0.0, predicted_air_j = 0.0, predicted_transition_j = 0.0;
  double predictedTotal() const {
    return predicted_ground_j + predicted_air_j + predicted_transition_j;
  }
};

/// Executive parameters. Timing rules here are also what the energy prediction assumes.
struct ExecutiveParams {
  double tick_s = 0.1;  ///< control cycle (DWA period)
  // Flight.
  FlightFollower flight_follower = FlightFollower::kTrajectory;
  /// Trajectory follower (control::FlightTrajectory): acceleration and jerk along the path, the
  /// profile's max_accel and the autopilot's PSC_JERK_XY (its input shaping follows such a
  /// trajectory exactly; its feedback keeps twice the acceleration for corrections); speeds are
  /// the profile's cruise speed, climb and descent rates. Corners are rounded within
  /// trajectory_corner_deviation_m of the planned path (part of the flight's tracking budget,
  /// planning/README.md).
  double trajectory_accel_mps2 = 1.5;
  double trajectory_jerk_mps3 = 5.0;
  double trajectory_corner_deviation_m = 0.03;
  /// The autopilot's loop delays the trajectory follower compensates
  /// (control::compensatedSetpoint): ages of the position and velocity estimates its controller
  /// acts on, and its lean response. Identified from a step response; the simulator's values.
  double fc_pose_delay_s = 0.3;
  double fc_velocity_delay_s = 0.1;
  double fc_attitude_lag_s = 0.15;
  /// Trajectory follower: where the landing spot leaves the airframe less than
  /// precise_arrival_room_m of room (Executive::landingSlack: known occupied voxels around the
  /// descent column, beyond the circumscribed radius), LAND is sent only once the autopilot holds
  /// the hand-over point this close horizontally and this still; elsewhere arrival_xy_m and
  /// arrival_speed_mps hold (the carrot follower always uses those). The room covers the relaxed
  /// tolerance and the autopilot's sway (a few cm).
  double precise_arrival_room_m = 0.25;
  double precise_arrival_xy_m = 0.03;
  double precise_arrival_speed_mps = 0.05;
  /// What the energy prediction allows for that: the mean time, after the trajectory's last
  /// set-point acted, until the autopilot's residual sway (a lightly damped mode of its delayed
  /// loop, about 3 s and a few cm in the simulator) is within them: 0.05-2.1 s over the
  /// shipped scenarios' flights.
  double precise_arrival_settle_s = 1.0;
  double carrot_lookahead_m = 0.8;  ///< stream the next waypoint when within this distance
  /// In flight, on each map change: known obstacles within the UAS sphere + margin of the next
  /// flight_check_ahead_m of the route make the executive climb over them (or land when that
  /// would pass flight_ceiling_m).
  double flight_check_ahead_m = 4.0;
  double flight_obstacle_margin_m = 0.1;
  double flight_ceiling_m = 3.5;
  double arrival_xy_m = 0.2;         ///< final air waypoint: horizontal tolerance
  double arrival_z_m = 0.2;          ///< final air waypoint: vertical tolerance
  double arrival_speed_mps = 0.25;   ///< and slower than this
  double takeoff_tolerance_m = 0.2;  ///< take-off complete this close to its altitude
  /// The autopilot's reaction delay to a new command (the paper: "approximately a second").
  double fc_latency_s = 1.0;
  /// Guided descent ends this high above the landing surface; LAND does the rest.
  double land_handover_height_m = 0.6;
  double land_speed_mps = 0.3;  ///< the autopilot's LAND_SPEED setting (final descent)
  // Localization checks.
  double localization_timeout_s = 0.5;  ///< no estimate for this long = lost
  double localization_jump_m = 0.5;     ///< an estimate this far from the previous = jump
  double air_hold_before_land_s = 3.0;  ///< localization lost in the air: hold, then land
  double ground_hold_timeout_s = 5.0;   ///< localization lost on the ground: wait, then abort
  // Per-state timeouts: fixed parts; the moving states add a multiple of the expected time.
  double planning_timeout_s = 5.0;
  double morph_timeout_s = 15.0;
  double arming_timeout_s = 15.0;
  double takeoff_timeout_s = 20.0;
  double landing_timeout_s = 40.0;
  double disarming_timeout_s = 15.0;
  double holding_timeout_s = 30.0;        ///< link gone in the air: hold this long, then report
  double motion_timeout_factor = 3.0;     ///< driving / flying: this x the expected time
  double motion_timeout_margin_s = 30.0;  ///< ... plus this
  double stop_speed_mps = 0.02;           ///< "stopped" for morphing
  /// Driving with no collision-free local command (every DWA sample and the recovery collide,
  /// e.g. beside a shelf end whose unseen side counts as obstacle): after stuck_replan_s the
  /// ground path is planned again as if blocked; after stuck_timeout_s the goal fails with
  /// `stuck` instead of waiting out the driving timeout (minutes on a long path).
  double stuck_replan_s = 2.0;
  double stuck_timeout_s = 10.0;
  /// A goal is planned again from where the robot is when its ground path is blocked with no
  /// ground alternative (on a live map: the robot has seen the wall): the policy then decides
  /// (ground-first flies). After this many re-plans of one goal it fails with no_path.
  int max_goal_replans = 20;
  /// Ground-first: a goal whose height differs from the map's drivable surface under it by more
  /// than this is not driven to (a platform top the live map has not seen yet is unknown ground
  /// at the ground height there).
  double goal_surface_tolerance_m = 0.1;
  /// Morphing to the UAS sweeps its circumscribed circle: the executive morphs where the costmap
  /// has that much room (+ margin), driving first to the nearest such spot within the radius.
  double morph_clearance_margin_m = 0.05;
  double morph_search_radius_m = 3.0;
  /// Energy-optimal on a map with unexplored space: when the roadmap has no plan for the goal,
  /// decide as ground-first does (ground path if the grid planner finds one, else the paper's
  /// fixed-height straight flight) instead of failing. False: fail the goal with no_path.
  bool explore_unknown_by_air = true;
};

}  // namespace morphnav::mission
