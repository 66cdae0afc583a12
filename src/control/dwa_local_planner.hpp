#pragma once
// Dynamic Window Approach (Fox, Burgard, Thrun 1997) as in ROS base_local_planner / dwa:
// sample (v, w) inside the window reachable within one control period under the acceleration
// limits, roll each out as a constant-twist unicycle arc over `sim_time`, reject any rollout
// whose footprint touches a lethal cell, and score the rest:
//   path_distance_bias * d(end, path) + alignment_bias * d(forward point, path)
//   + goal_distance_bias * d(forward point, local goal) + occdist_scale * max cell cost
//   + speed_bias * (1 - v / v_max)        (distances in cells, as ROS)
// plus rotate-in-place for large heading errors, oscillation suppression (no reversal of the
// turn direction until the robot has moved `oscillation_reset_m`) and a recovery when stuck.

#include <optional>

#include "control/footprint_checker.hpp"
#include "control/local_planner.hpp"
#include "robot/robot_profile.hpp"

namespace morphnav::control {

struct DwaParams {
  double sim_time = 1.7;  ///< rollout horizon, s
  double sim_dt = 0.1;    ///< rollout step, s
  int v_samples = 20;
  int w_samples = 20;
  double control_period = 0.1;  ///< dynamic window = accel * period
  double path_distance_bias = 32.0;
  double alignment_bias = 16.0;
  double goal_distance_bias = 24.0;
  double occdist_scale = 0.01;
  double speed_bias = 4.0;
  double forward_point_distance = 0.325;
  double lookahead_m = 1.5;            ///< local goal distance along the path
  double rotate_in_place_angle = 1.0;  ///< rad; larger heading errors turn on the spot
  double xy_goal_tolerance = 0.15;
  double oscillation_reset_m = 0.05;
  double stuck_timeout_s = 6.0;  ///< no progress for this long -> recovery
  double recovery_time_s = 1.5;
  bool allow_unknown = false;
  /// Keep the footprint off cells the map's observation layer marks unseen (never seen free,
  /// never stood on; a live map's Costmap2D::unseen), except what it sweeps turning where it
  /// stands: a wall the camera has not seen (below its minimum range, beside it) cannot be
  /// driven into. Off by default: a forward camera at the body's front never sees the cells
  /// just ahead of the front corners, so after a landing (ground around never seen) the robot
  /// could not move off (cast_arena, both policies, full stack: timeout at the last goal). No
  /// effect on maps without the layer. Costs a footprint walk per rollout pose while an unseen
  /// cell is within the rollouts' reach.
  bool refuse_unseen = false;
  /// rad: when every rollout is held back by unseen cells (or it is stuck beside them), heading
  /// errors above this turn the robot where it stands, so that the camera looks where the path
  /// goes.
  double look_turn_angle = 0.15;
};

class DwaLocalPlanner final : public LocalPlanner {
 public:
  DwaLocalPlanner(const DwaParams& params, const robot::GroundLimits& limits,
                  const FootprintChecker& footprint);

  void setPath(const std::vector<core::Vec2>& path) override;
  LocalPlanResult computeVelocity(const mapping::Costmap2D& map, const core::Pose2& pose,
                                  const Twist2& current, double now_s) override;
  const DwaParams& params() const { return params_; }

  /// Predicted poses of a constant twist from `start` (sim_time / sim_dt steps).
  void rollout(const core::Pose2& start, const Twist2& twist, std::vector<core::Pose2>& out) const;

 private:
  struct Score {
    bool valid = false;
    double total = 0.0;
  };
  Score scoreRollout(const mapping::Costmap2D& map, const std::vector<core::Pose2>& poses,
                     const Twist2& twist, std::size_t local_begin, std::size_t local_end,
                     const core::Vec2& local_goal) const;
  double distanceToPath(const core::Vec2& p, std::size_t begin, std::size_t end) const;
  std::size_t updateProgress(const core::Vec2& p);
  /// Footprint collision at `p`, including the unseen rule; `center_cost` gets the centre's cost.
  bool blocked(const mapping::Costmap2D& map, const core::Pose2& p,
               std::uint8_t* center_cost = nullptr) const;
  bool stoppingArcClear(const mapping::Costmap2D& map, const core::Pose2& from,
                        const Twist2& twist) const;
  /// Heading error (rad) to the point the robot aims at, from path index `begin`.
  double aimHeadingError(const core::Pose2& pose, std::size_t begin) const;
  /// A turn in place towards `dir` into `r`, when the turn (and the arc while it slows) is clear.
  bool turnInPlace(const mapping::Costmap2D& map, const core::Pose2& pose, const Twist2& current,
                   double dir, LocalPlanResult& r);
  bool rotationIsSafe(const mapping::Costmap2D& map, const core::Pose2& pose, double dir) const;
  LocalPlanResult recover(const mapping::Costmap2D& map, const core::Pose2& pose,
                          const Twist2& current, double now_s);

  DwaParams params_;
  robot::GroundLimits limits_;
  FootprintChecker footprint_;
  std::vector<core::Vec2> path_;
  std::size_t progress_ = 0;
  // Oscillation / stuck bookkeeping.
  core::Vec2 osc_anchor_ = core::Vec2::Zero();
  int last_turn_sign_ = 0;
  bool forbid_positive_turn_ = false, forbid_negative_turn_ = false;
  double best_goal_distance_ = 0.0;
  double last_progress_s_ = 0.0;
  std::optional<double> recovery_until_s_;
  std::vector<core::Pose2> scratch_;
  // This cycle's pose, and whether an unseen cell is within the rollouts' reach of it.
  core::Pose2 standing_;
  bool unseen_near_ = false;
};

}  // namespace morphnav::control
