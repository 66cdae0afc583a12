#pragma once
// Closed-loop harness for ground navigation tests: global A* (+ smoothing) and DWA driving a
// kinematic unicycle that obeys the commanded twist under the profile's acceleration limits.

#include <algorithm>
#include <vector>

#include "control/dwa_local_planner.hpp"
#include "planning/grid_astar.hpp"
#include "planning/grid_path_smoother.hpp"

namespace morphnav::testutil {

struct LoopOutcome {
  bool reached = false;
  bool planned = false;
  int steps = 0;
  int collisions = 0;       ///< poses whose full footprint touched a lethal cell
  int lethal_rollouts = 0;  ///< chosen rollouts with a pose in collision (must be 0)
  std::vector<core::Pose2> trajectory;
};

inline double approach(double cur, double target, double max_delta) {
  return cur + std::clamp(target - cur, -max_delta, max_delta);
}

inline LoopOutcome driveToGoal(const mapping::Costmap2D& map, const core::Pose2& start,
                               const core::Vec2& goal, const robot::GroundLimits& limits,
                               const control::FootprintChecker& fast,
                               const control::FootprintChecker& exact, double max_time_s = 120.0) {
  LoopOutcome out;
  planning::GridAStar astar;
  const auto plan = astar.plan(map, start.xy(), goal);
  if (!plan.ok()) return out;
  out.planned = true;
  planning::SmoothingParams sp;
  sp.output_spacing_m = 0.1;
  control::DwaLocalPlanner dwa({}, limits, fast);
  dwa.setPath(planning::smoothGridPath(astar, map, plan, sp));
  core::Pose2 pose = start;
  control::Twist2 vel;
  const double dt = dwa.params().control_period;
  for (double t = 0.0; t < max_time_s; t += dt) {
    const auto r = dwa.computeVelocity(map, pose, vel, t);
    if (r.status == control::LocalPlanStatus::kGoalReached) {
      out.reached = true;
      break;
    }
    for (const auto& p : r.best_rollout)
      out.lethal_rollouts += exact.check(map, p).collision;
    vel.v = approach(vel.v, r.cmd.v, limits.max_accel * dt);
    vel.w = approach(vel.w, r.cmd.w, limits.max_yaw_accel * dt);
    std::vector<core::Pose2> step;
    control::DwaParams one;
    one.sim_time = dt;
    one.sim_dt = dt;
    control::DwaLocalPlanner(one, limits, fast).rollout(pose, vel, step);
    pose = step.back();
    out.trajectory.push_back(pose);
    out.collisions += exact.check(map, pose).collision;
    ++out.steps;
  }
  return out;
}

}  // namespace morphnav::testutil
