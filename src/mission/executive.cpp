#include "mission/executive.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/logging.hpp"

namespace morphnav::mission {

using robot::LocomotionMode;

namespace {
std::string pct(double soc) {
  std::ostringstream s;
  s.precision(3);
  s << soc * 100.0 << " %";
  return s.str();
}
}  // namespace

Executive::Executive(ExecutiveContext ctx, Policy policy, ExecutiveParams params)
    : ctx_(ctx),
      policy_(policy),
      params_(params),
      profile_(
          (ctx.profile && ctx.maps && ctx.clock && ctx.fc && ctx.base && ctx.localization)
              ? *ctx.profile
              : throw std::invalid_argument(
                    "Executive: clock, fc, base, localization, profile and maps are required")),
      energy_(profile_),
      predictor_(energy_, params_) {
  const auto& map = ctx_.maps->costmap.costmap();
  const auto& cp = ctx_.maps->costmap.params();
  footprint_ = std::make_unique<control::FootprintChecker>(
      profile_.ugv, map.resolution(),
      control::InflationShape{cp.inscribed_radius, cp.inflation_radius, cp.cost_scaling});
  control::DwaParams dp;
  dp.control_period = params_.tick_s;
  dwa_ = std::make_unique<control::DwaLocalPlanner>(dp, profile_.ground, *footprint_);
}

void Executive::start(std::vector<world::Waypoint> goals) {
  goal_list_ = std::move(goals);
  reports_.clear();
  for (const auto& g : goal_list_) {
    GoalReport r;
    r.name = g.name;
    r.position = g.position;
    reports_.push_back(r);
  }
  goal_index_ = 0;
  if (goal_list_.empty()) {
    outcome_ = "success";
    transition(State::kDone, "no goals");
    return;
  }
  transition(State::kPlanning, "goal 1 '" + goal_list_[0].name + "' received");
}

void Executive::transition(State to, const std::string& reason) {
  log_.push_back({now(), state_, to, reason});
  core::logger()->info("mission: {} -> {} ({})", stateName(state_), stateName(to), reason);
  state_ = to;
  state_since_ = now();
  const auto& g = profile_.ground;
  (void)g;
  switch (to) {
    case State::kPlanning:
      deadline_ = now() + params_.planning_timeout_s;
      break;
    case State::kMorphingToUas:
    case State::kMorphingToUgv:
      deadline_ = now() + params_.morph_timeout_s;
      break;
    case State::kArming:
      deadline_ = now() + params_.arming_timeout_s;
      break;
    case State::kTakingOff:
      deadline_ = now() + params_.takeoff_timeout_s;
      break;
    case State::kLanding:
      deadline_ = now() + params_.landing_timeout_s;
      break;
    case State::kDisarming:
      deadline_ = now() + params_.disarming_timeout_s;
      break;
    case State::kHolding:
      deadline_ = now() + params_.holding_timeout_s;
      break;
    default:
      deadline_ = now() + 1e9;
      break;  // driving / flying set their own on entry
  }
}

void Executive::abort(const std::string& reason, const std::string& detail) {
  if (finished()) return;
  stopWheels();
  outcome_ = "aborted:" + reason;
  transition(State::kAborted, detail);
}

void Executive::failGoal(const std::string& reason, const std::string& detail) {
  if (finished()) return;
  stopWheels();
  outcome_ = "failed:" + reason;
  transition(State::kAborted, detail);
}

bool Executive::airborne() const {
  const auto& fs = ctx_.fc->state();
  if (state_ == State::kTakingOff || state_ == State::kFlying) return true;
  if (state_ == State::kLanding || (state_ == State::kHolding && hold_in_air_))
    return fs.landed != robot::LandedState::kOnGround;
  return false;
}

void Executive::noteMode(const char* word) {
  if (goal_index_ >= reports_.size()) return;
  auto& m = reports_[goal_index_].modes;
  if (m.empty() || m.back() != word) m.push_back(word);
}

void Executive::trackDistance() {
  if (!pose_ || goal_index_ >= reports_.size()) return;
  const core::Vec3 p = pose_->pose.position;
  if (prev_pos_) {
    const double d = (p - *prev_pos_).norm();
    if (state_ == State::kDriving) reports_[goal_index_].distance_ground_m += d;
    if (airborne()) reports_[goal_index_].distance_air_m += d;
  }
  prev_pos_ = p;
}

void Executive::notifyMapChanged(const std::string& why) {
  map_changed_ = true;
  core::logger()->info("mission: map changed ({})", why);
}

void Executive::tick() {
  if (finished() || state_ == State::kIdle) return;
  if (checkFailsafes()) return;
  trackDistance();
  if (now() > deadline_) {
    const std::string what = "timeout_" + std::string(stateName(state_));
    if (state_ == State::kLanding || state_ == State::kHolding) {
      // LAND already commanded (or the link is gone): nothing safer to do; hold and report.
      if (state_ == State::kLanding)
        transition(State::kHolding, "landing not confirmed: holding, reporting");
      abort(failsafe_.empty() ? what : failsafe_,
            std::string(stateName(state_)) + " exceeded its timeout");
    } else if (airborne()) {
      landNow(what, std::string(stateName(state_)) + " exceeded its timeout");
    } else {
      abort(what, std::string(stateName(state_)) + " exceeded its timeout");
    }
    return;
  }
  switch (state_) {
    case State::kPlanning:
      planCurrentGoal();
      break;
    case State::kDriving:
      tickDriving();
      break;
    case State::kMorphingToUas:
    case State::kMorphingToUgv:
      tickMorph();
      break;
    case State::kArming:
      tickArming();
      break;
    case State::kTakingOff:
      tickTakingOff();
      break;
    case State::kFlying:
      tickFlying();
      break;
    case State::kLanding:
      tickLanding();
      break;
    case State::kDisarming:
      tickDisarming();
      break;
    case State::kHolding:
      tickHolding();
      break;
    default:
      break;
  }
}

bool Executive::checkFailsafes() {
  const bool loc_handled = checkLocalization();
  if (loc_handled) return true;
  const auto& fs = ctx_.fc->state();
  // Flight-controller link lost while airborne. A LAND where it is may come down on an
  // obstacle (over the wall); in cruise, finish the planned (clear) flight on our own
  // localization and LAND at its landing point; otherwise LAND at once. Both go out even when
  // the autopilot is not heard (the loss may be one way).
  if (airborne() && !fs.connected && failsafe_ != "fc_link_lost") {
    if (state_ == State::kFlying && pose_) {
      failsafe_ = "fc_link_lost";
      log_.push_back({now(), state_, state_,
                      "flight-controller link lost in the air: continuing to the planned "
                      "landing point, then LAND"});
      return false;
    }
    landNow("fc_link_lost", "flight-controller link lost in the air");
    return true;
  }
  // MCU link lost on the ground: stop.
  const bool on_ground_state = state_ == State::kDriving || state_ == State::kMorphingToUas ||
                               state_ == State::kMorphingToUgv || state_ == State::kPlanning;
  if (on_ground_state && !ctx_.base->status().connected && ctx_.base->status().last_status_s >= 0) {
    abort("mcu_link_lost", "MCU link lost: wheels stopped");
    return true;
  }
  // Battery below the reserve in the air: land at once.
  const int rem = fs.battery_remaining_pct;
  const double reserve = profile_.battery.reserve_fraction;
  if ((state_ == State::kTakingOff || state_ == State::kFlying) && rem >= 0 &&
      rem / 100.0 < reserve && failsafe_.empty()) {
    landNow("battery_reserve",
            "battery " + pct(rem / 100.0) + " below the reserve " + pct(reserve) + ": landing now");
    return true;
  }
  return false;
}

bool Executive::checkLocalization() {
  const auto est = ctx_.localization->latest();
  const bool lost = !est || now() - est->stamp_s > params_.localization_timeout_s;
  std::string why = est ? "localization stale" : "localization lost";
  bool jumped = false;
  if (!lost && last_good_) {
    const double dt = std::max(1e-3, est->stamp_s - last_good_->stamp_s);
    const double expected = last_good_->velocity.norm() * dt + 0.05;
    const double jump = (est->pose.position - last_good_->pose.position).norm();
    if (jump > params_.localization_jump_m + expected) {
      jumped = true;
      why = "localization jumped " + std::to_string(jump) + " m";
    } else if (est->reset_counter != last_good_->reset_counter) {
      // A loop closure or relocalization moved the estimate by a plausible amount: take the
      // corrected pose and re-check the path against it, as after a map change.
      log_.push_back({now(), state_, state_,
                      "localization reset (loop closure / relocalization), corrected by " +
                          std::to_string(jump) + " m: re-checking the path"});
      map_changed_ = true;
    }
  }
  if (!lost && !jumped) {
    pose_ = est;
    last_good_ = est;
    if (!loc_ok_ && now() - loc_bad_since_ >= 1.0) {  // consistent again for a second
      loc_ok_ = true;
      if (state_ == State::kHolding && !hold_in_air_ && failsafe_ == "localization_lost") {
        failsafe_.clear();
        transition(State::kPlanning, "localization recovered: re-planning");
        return true;
      }
    }
    return false;
  }
  loc_bad_since_ = now();
  if (est) last_good_ = est;  // re-baseline: one jump is one event
  if (!loc_ok_ || state_ == State::kIdle || finished()) return false;
  if (state_ == State::kPlanning && !pose_) return false;  // first pose still to come
  loc_ok_ = false;
  enterLocalizationHold(jumped ? "localization_jump" : "localization_lost", why);
  return true;
}

void Executive::enterLocalizationHold(const std::string& failsafe, const std::string& why) {
  failsafe_ = failsafe;
  if (airborne()) {
    hold_in_air_ = true;
    hold_point_ = ctx_.fc->state().position;  // the autopilot's own estimate
    if (hold_point_) ctx_.fc->goTo(*hold_point_, std::nullopt);
    hold_until_ = now() + params_.air_hold_before_land_s;
    transition(State::kHolding, why + ": holding, then landing");
  } else {
    stopWheels();
    hold_in_air_ = false;
    hold_until_ = now() + params_.ground_hold_timeout_s;
    transition(State::kHolding, why + ": stopped");
  }
}

void Executive::landNow(const std::string& failsafe, const std::string& why) {
  failsafe_ = failsafe;
  cmd_ = ctx_.fc->setLandMode();
  land_sent_ = true;
  transition(State::kLanding, why);
}

void Executive::planCurrentGoal() {
  if (!pose_) return;  // wait for a pose (planning has a timeout)
  legs_.clear();
  leg_index_ = 0;
  std::string why;
  const bool ok = policy_ == Policy::kGroundFirst ? planGroundFirst(why) : planEnergyOptimal(why);
  if (!ok) {
    failGoal("no_path", "goal '" + goal_list_[goal_index_].name + "': " + why);
    return;
  }
  startNextLeg(why);
}

bool Executive::planGroundFirst(std::string& why, bool energy_takeoff_spot) {
  const core::Vec3 goal = goal_list_[goal_index_].position;
  const auto cfg = ctx_.base->status().configuration;
  const auto& map = ctx_.maps->costmap.costmap();
  // A goal above (or below) the surface the map has under it — a platform top not yet seen,
  // where a live map assumes unknown ground at the ground height — cannot be driven to.
  const double surface = surfaceHeightUnder(goal);
  if (std::abs(goal.z() - surface) > params_.goal_surface_tolerance_m) {
    why = "goal at z " + std::to_string(goal.z()) +
          " m is not on the drivable surface the map has "
          "there (z " +
          std::to_string(surface) + " m): fly";
    return appendFlightLegs(
        goal, energy_takeoff_spot ? takeoffSpotToward(pose_->pose.position, goal) : std::nullopt,
        energy_takeoff_spot, why);
  }
  const auto res = astar_.plan(map, pose_->pose.position.head<2>(), goal.head<2>());
  if (res.ok()) {
    if (cfg == LocomotionMode::kAir) {
      legs_.push_back(Leg::morph(goal, LocomotionMode::kGround));
      why = "reachable by ground: morph back to UGV, then drive";
    } else {
      why = "ground path found (" + std::to_string(res.length_m) + " m)";
    }
    legs_.push_back(Leg::drive(goal));
    return true;
  }
  why = "ground planner: " + std::string(planning::gridPlanStatusName(res.status)) + ": fly";
  std::optional<core::Vec3> spot;
  if (energy_takeoff_spot && cfg != LocomotionMode::kAir) {
    spot = takeoffSpotToward(pose_->pose.position, goal);
    if (spot) {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2) << " from the cheapest take-off spot (" << spot->x()
        << ", " << spot->y() << ")";
      why += s.str();
    }
  }
  return appendFlightLegs(goal, spot, energy_takeoff_spot, why);
}

bool Executive::appendFlightLegs(const core::Vec3& goal, std::optional<core::Vec3> morph_spot,
                                 bool lowest, std::string& why) {
  std::vector<Leg> legs;
  core::Vec3 from = pose_->pose.position;
  if (ctx_.base->status().configuration != LocomotionMode::kAir) {
    const core::Vec3 here = pose_->pose.position;
    // No spot with room nearby: morph here (the given maps' plans always have room).
    const core::Vec3 spot = morph_spot ? *morph_spot : morphSpotNear(here).value_or(here);
    if ((spot - here).head<2>().norm() > 0.05) legs.push_back(Leg::drive(spot));
    core::logger()->debug("mission: morph spot ({:.2f}, {:.2f}) from ({:.2f}, {:.2f})", spot.x(),
                          spot.y(), here.x(), here.y());
    legs.push_back(Leg::morph(spot, LocomotionMode::kAir));
    from = spot;
  }
  std::string blocked;
  const auto fly = flyLegTo(goal, from, lowest, blocked);
  if (!fly) {
    why += "; refused: " + blocked;
    return false;
  }
  legs.push_back(*fly);
  legs_.insert(legs_.end(), legs.begin(), legs.end());
  return true;
}

bool Executive::mapHasUnknown() const {
  const auto& cb = ctx_.maps->costmap;
  const auto& cm = cb.costmap();
  for (int j = 0; j < cm.sizeY(); ++j)
    for (int i = 0; i < cm.sizeX(); ++i)
      if (!cb.cellKnown(i, j)) return true;
  return false;
}

double Executive::motionDeadline(double expected_s) const {
  return now() + params_.motion_timeout_factor * expected_s + params_.motion_timeout_margin_s;
}

std::optional<Leg> Executive::flyLegTo(const core::Vec3& goal, const core::Vec3& from, bool lowest,
                                       std::string& blocked) const {
  // The paper: take off to a fixed height, straight line at that height, land on the target.
  // The height is above the ground, not above a raised take-off surface, but at least the
  // landing hand-over height above the take-off and landing surfaces. (From a 1.2 m platform
  // top, 1.8 m above it put the level D455 at 3 m over an open floor: no texture within its
  // 6 m depth range, SLAM lost, and the failsafe landed the robot.)
  Leg leg = Leg::fly(goal);
  const double base_z = pose_->pose.position.z();
  const double hop = params_.land_handover_height_m;
  double level = ctx_.maps->costmap.groundHeight() + profile_.air.takeoff_altitude;
  // The level leg clears the known obstacles under the line by the sphere + margin (and by a
  // little more than the flight's own obstacle check asks, so that it does not climb on the
  // way); what is not seen yet is the flight's check to find. `lowest` flies no higher: it
  // saves the climb and descent the fixed height adds over a low wall (cast_arena's 1 m
  // enclosure: 1.8 m -> about 1.7 m).
  const double r = profile_.uas.boundingSphereRadius() + params_.flight_obstacle_margin_m;
  const auto top = knownObstacleTop(from, goal, r, /*whole_column=*/true);
  const double over_top = top ? *top + r + params_.flight_obstacle_margin_m * 0.25 : -1e9;
  if (lowest) {
    level = top ? over_top : std::min(level, std::max(base_z, goal.z()) + hop);
  } else {
    level = std::max(level, over_top);
  }
  const double cruise_z = std::max({level, base_z + hop, goal.z() + hop});
  // The whole flight against the map, not the level leg alone: the climb above the take-off
  // spot and the descent to the hand-over point above the target, by the UAS sphere (a roof
  // over the target blocks the descent at any height; the paper's policy used to press against
  // it until the flight timed out).
  const double sphere = profile_.uas.boundingSphereRadius();
  const auto blockedBy = [&](const core::Vec3& a, const core::Vec3& b, const char* what) {
    const auto t = knownObstacleTop(a, b, sphere, /*whole_column=*/false);
    if (!t) return false;
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << "the " << what
      << " of the straight flight meets a known obstacle (top " << *t << " m)";
    blocked = s.str();
    return true;
  };
  const core::Vec3 climb0(from.x(), from.y(), base_z + hop), climb1(from.x(), from.y(), cruise_z);
  const core::Vec3 over(goal.x(), goal.y(), cruise_z), handover(goal.x(), goal.y(), goal.z() + hop);
  if (cruise_z > params_.flight_ceiling_m) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << "the straight flight would need " << cruise_z
      << " m, above the flight ceiling (" << params_.flight_ceiling_m << " m)";
    blocked = s.str();
    return std::nullopt;
  }
  if (blockedBy(climb0, climb1, "climb") || blockedBy(over, handover, "descent")) {
    return std::nullopt;
  }
  leg.takeoff_altitude = cruise_z - base_z;
  leg.route = {over};
  return leg;
}

bool Executive::planEnergyOptimal(std::string& why) {
  if (!ctx_.multimodal) {
    why = "energy-optimal needs the multi-modal planner";
    return false;
  }
  planning::MultiModalQuery q;
  q.start = pose_->pose.position;
  q.start_mode = ctx_.base->status().configuration;
  q.goal = goal_list_[goal_index_].position;
  planning::MultiModalPlan plan;
  try {
    plan = ctx_.multimodal->plan(q);
  } catch (const std::exception& e) {
    plan.feasible = false;
    plan.reason = e.what();
  }
  if (!plan.feasible) {
    why = "multi-modal plan infeasible: " + plan.reason;
    if (!params_.explore_unknown_by_air || !mapHasUnknown()) return false;
    // On a map still being built the roadmap only knows explored air (unknown is never free for
    // flight), so a goal behind a wall the camera cannot see over, or a take-off under unseen
    // air, has no plan yet: decide as the paper does (drive if the ground planner finds a path,
    // else the fixed-height straight flight) and plan again at the next goal.
    std::string paper_why;
    const bool ok = planGroundFirst(paper_why, /*energy_takeoff_spot=*/true);
    why += "; not decidable on the known map, the paper's policy: " + paper_why;
    return ok;
  }
  for (const auto& s : plan.segments) {
    if (s.waypoints.empty()) continue;
    switch (s.mode) {
      case planning::SegmentMode::kGround:
        legs_.push_back(Leg::drive(s.waypoints.back()));
        break;
      case planning::SegmentMode::kTransition:
        legs_.push_back(Leg::morph(s.waypoints.front(), s.morph_to));
        break;
      case planning::SegmentMode::kAir: {
        // waypoints: ground point, take-off point above it, ..., point above landing, ground.
        const auto& w = s.waypoints;
        Leg leg = Leg::fly(w.back());
        leg.takeoff_altitude = w.size() > 1 ? w[1].z() - w[0].z() : params_.land_handover_height_m;
        for (std::size_t i = 2; i + 1 < w.size(); ++i)
          leg.route.push_back(w[i]);
        if (leg.route.empty())
          leg.route.push_back(w.back() + core::Vec3(0, 0, leg.takeoff_altitude));
        legs_.push_back(leg);
        break;
      }
    }
  }
  std::ostringstream s;
  s << "multi-modal plan: " << plan.segments.size() << " segments, " << plan.transitions
    << " transitions, " << static_cast<int>(plan.energyTotal()) << " J";
  why = s.str();
  return true;
}

void Executive::startNextLeg(const std::string& reason) {
  if (leg_index_ >= legs_.size()) {
    goalReached();
    return;
  }
  const Leg& leg = legs_[leg_index_];
  std::string why;
  switch (leg.kind) {
    case Leg::Kind::kDrive:
      noteMode("ground");
      transition(State::kDriving, reason);
      if (!startDriving(leg.target, why)) failGoal("no_path", why);  // sets the deadline
      break;
    case Leg::Kind::kMorph:
      morph_ticket_.reset();
      morph_attempts_ = 0;
      noteMode("transition");
      transition(
          leg.morph_to == LocomotionMode::kAir ? State::kMorphingToUas : State::kMorphingToUgv,
          reason);
      break;
    case Leg::Kind::kFly:
      cmd_.reset();
      cmd_stage_ = 0;
      transition(State::kArming, reason);
      break;
  }
}

void Executive::goalReached() {
  GoalReport& r = reports_[goal_index_];
  r.reached = true;
  ++goal_index_;
  goal_replans_ = 0;
  if (goal_index_ >= goal_list_.size()) {
    outcome_ = "success";
    transition(State::kDone, "goal '" + r.name + "' reached; all goals reached");
    return;
  }
  transition(State::kPlanning,
             "goal '" + r.name + "' reached; next goal '" + goal_list_[goal_index_].name + "'");
}

}  // namespace morphnav::mission
