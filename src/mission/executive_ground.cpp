// Executive: driving (grid A* + smoothing + ReplanPolicy + DWA) and morphing.
#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <queue>
#include <sstream>
#include <vector>

#include "core/logging.hpp"
#include "mission/executive.hpp"
#include "planning/grid_path_smoother.hpp"

namespace morphnav::mission {

using robot::LocomotionMode;

namespace {
double polylineLength(const std::vector<core::Vec2>& p, std::size_t from = 0) {
  double len = 0.0;
  for (std::size_t i = from + 1; i < p.size(); ++i)
    len += (p[i] - p[i - 1]).norm();
  return len;
}
std::size_t nearestVertex(const std::vector<core::Vec2>& p, const core::Vec2& q) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if ((p[i] - q).squaredNorm() < (p[best] - q).squaredNorm()) best = i;
  return best;
}
}  // namespace

std::optional<core::Vec3> Executive::morphSpotNear(const core::Vec3& here) const {
  return searchMorphSpot(here, nullptr);
}

std::optional<core::Vec3> Executive::takeoffSpotToward(const core::Vec3& here,
                                                       const core::Vec3& goal) const {
  return searchMorphSpot(here, &goal);
}

std::optional<core::Vec3> Executive::searchMorphSpot(const core::Vec3& here,
                                                     const core::Vec3* goal) const {
  // The UAS configuration is wider than the UGV: morphing sweeps its circumscribed circle.
  const double need = profile_.uas.circumscribedRadius() + params_.morph_clearance_margin_m;
  const auto& cb = ctx_.maps->costmap;
  const auto& map = cb.costmap();
  const auto& dist = cb.obstacleDistance();
  int sx = 0, sy = 0;
  if (!map.worldToMap(here.x(), here.y(), sx, sy)) return std::nullopt;
  if (!goal && dist[map.index(sx, sy)] >= need) return here;
  // 8-connected paths over cells the robot's centre may occupy; with a goal, over seen cells
  // only (a spot must be known to have room) and as far as they reach.
  const int reach =
      goal ? std::max(map.sizeX(), map.sizeY())
           : static_cast<int>(std::ceil(params_.morph_search_radius_m / map.resolution()));
  const double c_ground = energy_.groundCostPerMetre() * map.resolution();
  const double c_air = energy_.airCostPerMetre();
  std::optional<core::Vec3> best;
  double best_score = std::numeric_limits<double>::infinity();
  std::vector<float> cost(map.cellCount(), std::numeric_limits<float>::infinity());
  using Item = std::pair<float, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  cost[map.index(sx, sy)] = 0.0f;
  open.push({0.0f, map.index(sx, sy)});
  while (!open.empty()) {
    const auto [c, idx] = open.top();
    open.pop();
    if (c > cost[idx]) continue;
    const int x = static_cast<int>(idx % static_cast<std::size_t>(map.sizeX()));
    const int y = static_cast<int>(idx / static_cast<std::size_t>(map.sizeX()));
    if (dist[idx] >= need) {
      const core::Vec2 w = map.mapToWorld(x, y);
      if (!goal) return core::Vec3(w.x(), w.y(), here.z());
      const double score = c_ground * c + c_air * (goal->head<2>() - w).norm();
      if (score < best_score) {
        best_score = score;
        best = core::Vec3(w.x(), w.y(), here.z());
      }
    }
    // Every spot popped later scores at least c_ground x its drive, which is beyond the best.
    if (goal && best && c_ground * c > best_score) break;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || !map.inBounds(nx, ny)) continue;
        if (std::abs(nx - sx) > reach || std::abs(ny - sy) > reach) continue;
        if (map.cost(nx, ny) >= mapping::kInscribedInflatedObstacle) continue;
        if (goal && !cb.cellKnown(nx, ny)) continue;
        const std::size_t n = map.index(nx, ny);
        const float nc = c + ((dx != 0 && dy != 0) ? 1.41421356f : 1.0f);
        if (nc < cost[n]) {
          cost[n] = nc;
          open.push({nc, n});
        }
      }
    }
  }
  return best;
}

bool Executive::startDriving(const core::Vec3& target, std::string& why) {
  const auto& map = ctx_.maps->costmap.costmap();
  const auto res = astar_.plan(map, pose_->pose.position.head<2>(), target.head<2>());
  if (!res.ok()) {
    why = "ground planner: " + std::string(planning::gridPlanStatusName(res.status));
    return false;
  }
  replan_.setPath(map, res);
  planning::SmoothingParams sp;
  sp.output_spacing_m = 0.1;
  drive_path_ = planning::smoothGridPath(astar_, map, res, sp);
  dwa_->setPath(drive_path_);
  drive_target_ = target;
  drive_pred_length_ = polylineLength(drive_path_);
  stuck_since_ = -1.0;
  stuck_replanned_ = false;
  map_changed_ = false;
  const double expected = drive_pred_length_ / profile_.ground.cruise_speed;
  deadline_ = motionDeadline(expected);
  return true;
}

bool Executive::replanGround(planning::ReplanReason reason) {
  const auto& map = ctx_.maps->costmap.costmap();
  const core::Vec2 here = pose_->pose.position.head<2>();
  const auto res = astar_.plan(map, here, drive_target_.head<2>());
  if (!res.ok()) {
    if (reason == planning::ReplanReason::kPathBlocked) return false;
    replan_.acknowledgeMap(map);
    return true;
  }
  if (!replan_.shouldAdopt(astar_, map, res, reason)) {
    replan_.acknowledgeMap(map);
    return true;
  }
  // The prediction follows what is driven: drop the old remainder, add the new path.
  drive_pred_length_ -= polylineLength(drive_path_, nearestVertex(drive_path_, here));
  replan_.setPath(map, res);
  planning::SmoothingParams sp;
  sp.output_spacing_m = 0.1;
  drive_path_ = planning::smoothGridPath(astar_, map, res, sp);
  dwa_->setPath(drive_path_);
  const double length = polylineLength(drive_path_);
  drive_pred_length_ += length;
  // A path learned on the way (a wall's end farther than the first plan assumed) gets the time
  // to drive it, as a new flight route does; the driving timeout is for a robot that stopped
  // making way, not for one that found the detour long.
  deadline_ = std::max(deadline_, motionDeadline(length / profile_.ground.cruise_speed));
  log_.push_back(
      {now(), state_, state_, "re-planned: " + std::string(planning::replanReasonName(reason))});
  return true;
}

void Executive::stopWheels() {
  ctx_.base->setWheelVelocities({});
}

void Executive::tickDriving() {
  const auto& map = ctx_.maps->costmap.costmap();
  const core::Pose2 pose{pose_->pose.position.x(), pose_->pose.position.y(), pose_->pose.yaw()};
  auto reason = replan_.check(astar_, map, pose.xy());
  if (map_changed_ && reason == planning::ReplanReason::kNone)
    reason = planning::ReplanReason::kMapChangedOnPath;
  map_changed_ = false;
  if (reason != planning::ReplanReason::kNone && !replanGround(reason)) {
    stopWheels();
    if (goal_replans_ >= params_.max_goal_replans) {
      failGoal("no_path", "ground path blocked and no alternative, " +
                              std::to_string(goal_replans_) + " re-plans of this goal");
      return;
    }
    ++goal_replans_;
    transition(State::kPlanning,
               "ground path blocked, no ground alternative: re-planning the goal");
    return;
  }
  const auto& odo = ctx_.base->status().odometry;
  const auto r = dwa_->computeVelocity(map, pose, {odo.linear, odo.angular}, now());
  if (r.status != last_local_status_) {
    core::logger()->debug("mission: local planner {} at ({:.2f}, {:.2f}, {:.2f}) t={:.1f}",
                          control::localPlanStatusName(r.status), pose.x, pose.y, pose.yaw, now());
    last_local_status_ = r.status;
  }
  if (r.status == control::LocalPlanStatus::kNoValidCommand) {
    if (stuck_since_ < 0.0) stuck_since_ = now();
    const double stuck = now() - stuck_since_;
    if (stuck >= params_.stuck_timeout_s) {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2) << "stuck: no collision-free local command for "
        << stuck << " s at (" << pose.x << ", " << pose.y << ")";
      failGoal("stuck", s.str());
      return;
    }
    if (stuck >= params_.stuck_replan_s && !stuck_replanned_) {
      stuck_replanned_ = true;
      if (!replanGround(planning::ReplanReason::kPathBlocked)) {
        stopWheels();
        ++goal_replans_;
        transition(State::kPlanning, "stuck with no ground alternative: re-planning the goal");
        return;
      }
    }
  } else {
    stuck_since_ = -1.0;
    stuck_replanned_ = false;
  }
  if (r.status == control::LocalPlanStatus::kGoalReached) {
    stopWheels();
    if (std::abs(odo.linear) > params_.stop_speed_mps ||
        std::abs(odo.angular) > 5 * params_.stop_speed_mps)
      return;  // settle before the next leg (morphing refuses a moving robot)
    reports_[goal_index_].predicted_ground_j += predictor_.groundJ(drive_pred_length_);
    ++leg_index_;
    startNextLeg("arrived at " +
                 std::string(leg_index_ >= legs_.size() ? "the goal" : "the leg end") +
                 " by ground");
    return;
  }
  const double wheel_r = 0.5 * profile_.wheel_diameter;
  ctx_.base->setWheelVelocities(
      robot::unicycleToWheels(r.cmd.v, r.cmd.w, profile_.ground.track_width, wheel_r));
}

void Executive::tickMorph() {
  const LocomotionMode target =
      state_ == State::kMorphingToUas ? LocomotionMode::kAir : LocomotionMode::kGround;
  const auto& st = ctx_.base->status();
  if (!morph_ticket_) {
    stopWheels();
    if (std::abs(st.odometry.linear) > params_.stop_speed_mps) return;  // still rolling
    morph_ticket_ = ctx_.base->morphTo(target);
    ++morph_attempts_;
    return;
  }
  const auto cs = ctx_.base->commandStatus(*morph_ticket_);
  if (!cs.done()) return;
  if (cs.ok() && st.configuration == target) {
    ++morphs_;
    const LocomotionMode from =
        target == LocomotionMode::kAir ? LocomotionMode::kGround : LocomotionMode::kAir;
    reports_[goal_index_].predicted_transition_j += predictor_.morphJ(from, target);
    morph_ticket_.reset();
    ++leg_index_;
    startNextLeg("morphed to " + std::string(robot::configurationName(target)));
    return;
  }
  const std::string detail = std::string(robot::commandStateName(cs.state)) +
                             (cs.detail.empty() ? "" : " (" + cs.detail + ")");
  morph_ticket_.reset();
  if (morph_attempts_ < 2) {
    log_.push_back({now(), state_, state_, "morph failed: " + detail + "; retrying once"});
    deadline_ = now() + params_.morph_timeout_s;
    return;  // the next tick sends it again
  }
  abort("morph_failed",
        "morph to " + std::string(robot::configurationName(target)) + " failed twice: " + detail);
}

}  // namespace morphnav::mission
