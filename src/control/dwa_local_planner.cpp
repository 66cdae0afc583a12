#include "control/dwa_local_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace morphnav::control {
namespace {

double pointSegmentDistance(const core::Vec2& p, const core::Vec2& a, const core::Vec2& b) {
  const core::Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

int signOf(double w) {
  return w > 0.05 ? 1 : (w < -0.05 ? -1 : 0);
}

}  // namespace

std::string_view localPlanStatusName(LocalPlanStatus s) {
  switch (s) {
    case LocalPlanStatus::kFollowing:
      return "following";
    case LocalPlanStatus::kRotatingInPlace:
      return "rotating_in_place";
    case LocalPlanStatus::kGoalReached:
      return "goal_reached";
    case LocalPlanStatus::kRecovering:
      return "recovering";
    case LocalPlanStatus::kNoValidCommand:
      return "no_valid_command";
  }
  return "unknown";
}

DwaLocalPlanner::DwaLocalPlanner(const DwaParams& params, const robot::GroundLimits& limits,
                                 const FootprintChecker& footprint)
    : params_(params), limits_(limits), footprint_(footprint) {}

void DwaLocalPlanner::setPath(const std::vector<core::Vec2>& path) {
  path_ = path;
  progress_ = 0;
  last_turn_sign_ = 0;
  forbid_positive_turn_ = forbid_negative_turn_ = false;
  best_goal_distance_ = std::numeric_limits<double>::infinity();
  last_progress_s_ = std::numeric_limits<double>::quiet_NaN();
  recovery_until_s_.reset();
}

void DwaLocalPlanner::rollout(const core::Pose2& start, const Twist2& twist,
                              std::vector<core::Pose2>& out) const {
  out.clear();
  const int steps = std::max(1, static_cast<int>(std::lround(params_.sim_time / params_.sim_dt)));
  core::Pose2 p = start;
  for (int i = 0; i < steps; ++i) {
    // Exact integration of a constant-twist arc (midpoint heading is exact for the chord).
    const double dth = twist.w * params_.sim_dt;
    const double mid = p.yaw + 0.5 * dth;
    const double chord = std::abs(dth) > 1e-9 ? 2.0 * twist.v / twist.w * std::sin(0.5 * dth)
                                              : twist.v * params_.sim_dt;
    p.x += chord * std::cos(mid);
    p.y += chord * std::sin(mid);
    p.yaw = core::wrapAngle(p.yaw + dth);
    out.push_back(p);
  }
}

double DwaLocalPlanner::distanceToPath(const core::Vec2& p, std::size_t begin,
                                       std::size_t end) const {
  if (begin >= end) return (p - path_[begin]).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = begin; i < end; ++i) {
    best = std::min(best, pointSegmentDistance(p, path_[i], path_[i + 1]));
  }
  return best;
}

std::size_t DwaLocalPlanner::updateProgress(const core::Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = progress_;
  double ahead = 0.0;
  for (std::size_t i = progress_; i < path_.size(); ++i) {
    if (i > progress_) ahead += (path_[i] - path_[i - 1]).norm();
    if (ahead > 2.0 * params_.lookahead_m) break;
    const double d = (path_[i] - p).norm();
    if (d < best) {
      best = d;
      best_i = i;
    }
  }
  progress_ = best_i;
  return progress_;
}

DwaLocalPlanner::Score DwaLocalPlanner::scoreRollout(const mapping::Costmap2D& map,
                                                     const std::vector<core::Pose2>& poses,
                                                     const Twist2& twist, std::size_t local_begin,
                                                     std::size_t local_end,
                                                     const core::Vec2& local_goal) const {
  Score s;
  std::uint8_t max_cost = 0;
  for (const auto& p : poses) {
    std::uint8_t c = 0;
    if (blocked(map, p, &c)) return s;
    max_cost = std::max(max_cost, c);
  }
  // The robot must also be able to stop on the same arc after the horizon; otherwise the next
  // cycle's window may hold no safe command at all (a dead end DWA drove into).
  if (!stoppingArcClear(map, poses.back(), twist)) return s;
  const double res = map.resolution();
  const core::Pose2& end = poses.back();
  const core::Vec2 end_xy = end.xy();
  const core::Vec2 fwd =
      end_xy + params_.forward_point_distance * core::Vec2(std::cos(end.yaw), std::sin(end.yaw));
  const double d_path = distanceToPath(end_xy, local_begin, local_end) / res;
  const double d_align = distanceToPath(fwd, local_begin, local_end) / res;
  const double d_goal = (end_xy - local_goal).norm() / res;
  // Near the final goal the forward point overshoots it: drop the alignment term (as ROS dwa).
  const bool near_goal = (end_xy - path_.back()).norm() < 2.0 * params_.forward_point_distance;
  s.valid = true;
  s.total = params_.path_distance_bias * d_path +
            (near_goal ? 0.0 : params_.alignment_bias * d_align) +
            params_.goal_distance_bias * d_goal + params_.occdist_scale * max_cost +
            params_.speed_bias * (1.0 - twist.v / limits_.max_speed);
  return s;
}

bool DwaLocalPlanner::blocked(const mapping::Costmap2D& map, const core::Pose2& p,
                              std::uint8_t* center_cost) const {
  const FootprintCost fc = footprint_.check(map, p, params_.allow_unknown);
  if (center_cost) *center_cost = fc.center_cost;
  if (fc.collision) return true;
  return unseen_near_ && footprint_.entersUnseen(map, p, standing_.xy());
}

bool DwaLocalPlanner::stoppingArcClear(const mapping::Costmap2D& map, const core::Pose2& from,
                                       const Twist2& twist) const {
  if (twist.v <= 0.0) return true;
  // Decelerate at the limit, keeping the curvature w / v.
  core::Pose2 p = from;
  double v = twist.v;
  const double curvature = twist.w / twist.v;
  while (v > 0.0) {
    v = std::max(0.0, v - limits_.max_accel * params_.sim_dt);
    const double ds = v * params_.sim_dt;
    p.x += ds * std::cos(p.yaw);
    p.y += ds * std::sin(p.yaw);
    p.yaw = core::wrapAngle(p.yaw + curvature * ds);
    if (blocked(map, p)) return false;
  }
  return true;
}

bool DwaLocalPlanner::rotationIsSafe(const mapping::Costmap2D& map, const core::Pose2& pose,
                                     double dir) const {
  for (int k = 1; k <= 6; ++k) {
    core::Pose2 p = pose;
    p.yaw = core::wrapAngle(pose.yaw + dir * 0.1 * k);
    if (blocked(map, p)) return false;
  }
  return true;
}

double DwaLocalPlanner::aimHeadingError(const core::Pose2& pose, std::size_t begin) const {
  // The aim is half way (in path points) to the local goal at lookahead_m along the path.
  std::size_t end = std::min(begin, path_.size() - 1);
  double along = 0.0;
  while (end + 1 < path_.size() && along < params_.lookahead_m) {
    along += (path_[end + 1] - path_[end]).norm();
    ++end;
  }
  const core::Vec2 aim = path_[std::min(end, begin + std::max<std::size_t>(1, (end - begin) / 2))];
  return core::angleDiff(std::atan2(aim.y() - pose.y, aim.x() - pose.x), pose.yaw);
}

LocalPlanResult DwaLocalPlanner::recover(const mapping::Costmap2D& map, const core::Pose2& pose,
                                         const Twist2& current, double now_s) {
  (void)current;
  LocalPlanResult r;
  r.status = LocalPlanStatus::kRecovering;
  // Held back by cells it has not seen: first turn where it stands towards the path, to look.
  if (unseen_near_) {
    const double err = aimHeadingError(pose, progress_);
    const double dir = err > 0 ? 1.0 : -1.0;
    if (std::abs(err) > params_.look_turn_angle && rotationIsSafe(map, pose, dir)) {
      r.cmd = {0.0, dir * 0.5 * limits_.max_yaw_rate};
      return r;
    }
  }
  // Back up slowly when the space behind is free, otherwise turn where it is safe.
  const Twist2 back{-std::min(0.1, std::max(limits_.max_reverse_speed, 0.0)), 0.0};
  if (back.v < 0.0) {
    rollout(pose, back, scratch_);
    bool ok = true;
    for (const auto& p : scratch_)
      ok = ok && !blocked(map, p);
    if (ok) {
      r.cmd = back;
      r.best_rollout = scratch_;
      return r;
    }
  }
  for (double dir : {1.0, -1.0}) {
    if (rotationIsSafe(map, pose, dir)) {
      r.cmd = {0.0, dir * 0.5 * limits_.max_yaw_rate};
      return r;
    }
  }
  (void)now_s;
  r.status = LocalPlanStatus::kNoValidCommand;
  return r;
}

bool DwaLocalPlanner::turnInPlace(const mapping::Costmap2D& map, const core::Pose2& pose,
                                  const Twist2& current, double dir, LocalPlanResult& r) {
  if (!rotationIsSafe(map, pose, dir)) return false;
  const double dt = params_.control_period;
  r.status = LocalPlanStatus::kRotatingInPlace;
  r.cmd.v = std::max(0.0, current.v - limits_.max_accel * dt);
  r.cmd.w = std::clamp(current.w + dir * limits_.max_yaw_accel * dt, -limits_.max_yaw_rate,
                       limits_.max_yaw_rate);
  if (dir * r.cmd.w < 0.0) r.cmd.w = 0.0;
  // While it slows down the robot still moves: take the turn only if that arc is clear.
  rollout(pose, r.cmd, scratch_);
  for (const auto& p : scratch_) {
    if (blocked(map, p)) {
      r = {};
      return false;
    }
  }
  r.best_rollout = scratch_;
  return true;
}

LocalPlanResult DwaLocalPlanner::computeVelocity(const mapping::Costmap2D& map,
                                                 const core::Pose2& pose, const Twist2& current,
                                                 double now_s) {
  LocalPlanResult r;
  if (path_.empty()) return r;
  const core::Vec2 xy = pose.xy();
  standing_ = pose;
  // Rollouts (and the stopping arcs after them) stay within this of the robot.
  const double reach = limits_.max_speed * (params_.sim_time +
                                            limits_.max_speed / std::max(limits_.max_accel, 1e-3)) +
                       footprint_.reach() + map.resolution();
  unseen_near_ = params_.refuse_unseen && FootprintChecker::unseenWithin(map, xy, reach);
  if ((xy - path_.back()).norm() <= params_.xy_goal_tolerance) {
    r.status = LocalPlanStatus::kGoalReached;
    return r;
  }
  if (recovery_until_s_) {
    if (now_s < *recovery_until_s_) return recover(map, pose, current, now_s);
    recovery_until_s_.reset();
    last_progress_s_ = now_s;
  }

  // Local window of the path and the local goal at `lookahead_m` along it.
  const std::size_t begin = updateProgress(xy);
  std::size_t end = begin;
  double along = 0.0;
  while (end + 1 < path_.size() && along < params_.lookahead_m) {
    along += (path_[end + 1] - path_[end]).norm();
    ++end;
  }
  const core::Vec2 local_goal = path_[end];

  // Stuck detection on the distance still to go.
  double remaining = (xy - path_[begin]).norm();
  for (std::size_t i = begin; i + 1 < path_.size(); ++i)
    remaining += (path_[i + 1] - path_[i]).norm();
  if (std::isnan(last_progress_s_) || remaining < best_goal_distance_ - 0.05) {
    best_goal_distance_ = std::min(best_goal_distance_, remaining);
    last_progress_s_ = now_s;
  } else if (now_s - last_progress_s_ > params_.stuck_timeout_s) {
    recovery_until_s_ = now_s + params_.recovery_time_s;
    best_goal_distance_ = remaining;
    return recover(map, pose, current, now_s);
  }

  // Oscillation bookkeeping: moving far enough clears the turn-direction restriction.
  if ((xy - osc_anchor_).norm() > params_.oscillation_reset_m) {
    osc_anchor_ = xy;
    forbid_positive_turn_ = forbid_negative_turn_ = false;
  }

  // Rotate in place when the path leaves at a large angle.
  const double dt = params_.control_period;
  const double heading_error = aimHeadingError(pose, begin);
  if (std::abs(heading_error) > params_.rotate_in_place_angle &&
      turnInPlace(map, pose, current, heading_error > 0 ? 1.0 : -1.0, r)) {
    return r;
  }

  // Dynamic window.
  const double v_lo = std::max(0.0, current.v - limits_.max_accel * dt);
  const double v_hi = std::min(limits_.max_speed, current.v + limits_.max_accel * dt);
  const double w_lo = std::max(-limits_.max_yaw_rate, current.w - limits_.max_yaw_accel * dt);
  const double w_hi = std::min(limits_.max_yaw_rate, current.w + limits_.max_yaw_accel * dt);
  const int nv = std::max(1, params_.v_samples), nw = std::max(1, params_.w_samples);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nv; ++i) {
    const double v = nv == 1 ? v_hi : v_lo + (v_hi - v_lo) * i / (nv - 1);
    for (int j = 0; j < nw; ++j) {
      const double w = nw == 1 ? 0.0 : w_lo + (w_hi - w_lo) * j / (nw - 1);
      ++r.total_samples;
      if ((forbid_positive_turn_ && w > 0.05) || (forbid_negative_turn_ && w < -0.05)) continue;
      rollout(pose, {v, w}, scratch_);
      const Score s = scoreRollout(map, scratch_, {v, w}, begin, end, local_goal);
      if (!s.valid) continue;
      ++r.valid_samples;
      if (s.total < best) {
        best = s.total;
        r.cmd = {v, w};
        r.best_rollout = scratch_;
      }
    }
  }
  if (r.valid_samples == 0) {
    // Held back by cells it has not seen: turn towards the path where it stands, to look.
    LocalPlanResult turn;
    if (unseen_near_ && std::abs(heading_error) > params_.look_turn_angle &&
        turnInPlace(map, pose, current, heading_error > 0 ? 1.0 : -1.0, turn)) {
      turn.total_samples = r.total_samples;
      return turn;
    }
    // Brake along the current arc (reachable within one period, checked clear when chosen).
    r.status = LocalPlanStatus::kNoValidCommand;
    const double v = std::max(0.0, current.v - limits_.max_accel * dt);
    r.cmd = {v, current.v > 0.0 ? current.w * v / current.v : 0.0};
    return r;
  }
  // A reversal of the turn direction before moving `oscillation_reset_m` forbids turning back.
  const int sign = signOf(r.cmd.w);
  if (sign != 0 && last_turn_sign_ != 0 && sign != last_turn_sign_) {
    if (sign > 0) forbid_negative_turn_ = true;
    if (sign < 0) forbid_positive_turn_ = true;
  }
  if (sign != 0) last_turn_sign_ = sign;
  r.status = LocalPlanStatus::kFollowing;
  return r;
}

}  // namespace morphnav::control
