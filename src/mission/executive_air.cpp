// Executive: guided flight through the FlightController (GUIDED, arm, take off, a carrot along
// the route, guided descent, LAND, disarm) and the holding state.
#include <algorithm>
#include <cmath>

#include <octomap/OcTree.h>

#include "mission/executive.hpp"

namespace morphnav::mission {

namespace {
std::string describe(const robot::CommandStatus& s) {
  return std::string(robot::commandStateName(s.state)) + (s.detail.empty() ? "" : " " + s.detail);
}
}  // namespace

void Executive::tickArming() {
  auto& fc = *ctx_.fc;
  if (!fc.state().connected) return;  // wait for the link (the state has a timeout)
  if (cmd_stage_ == 0) {
    const int rem = fc.state().battery_remaining_pct;
    const double reserve = profile_.battery.reserve_fraction;
    if (rem >= 0 && rem / 100.0 < reserve) {
      abort("battery_reserve", "take-off refused: battery " + std::to_string(rem) +
                                   " % below the reserve " +
                                   std::to_string(static_cast<int>(reserve * 100)) + " %");
      return;
    }
    cmd_ = fc.setGuided();
    cmd_stage_ = 1;
    return;
  }
  const auto st = fc.commandStatus(*cmd_);
  if (!st.done()) return;
  if (!st.ok()) {
    abort("arming_failed", std::string(cmd_stage_ == 1 ? "GUIDED" : "arm") + " " + describe(st));
    return;
  }
  if (cmd_stage_ == 1) {
    cmd_ = fc.arm();
    cmd_stage_ = 2;
  } else if (fc.state().armed) {
    cmd_.reset();
    cmd_stage_ = 0;
    surface_z_ = pose_->pose.position.z();
    noteMode("air");
    transition(State::kTakingOff, "GUIDED and armed");
  }
}

void Executive::tickTakingOff() {
  auto& fc = *ctx_.fc;
  const Leg& leg = legs_[leg_index_];
  if (cmd_stage_ == 0) {
    cmd_ = fc.takeoff(leg.takeoff_altitude);
    cmd_stage_ = 1;
    return;
  }
  const auto st = fc.commandStatus(*cmd_);
  if (!st.done()) return;
  if (!st.ok()) {
    // Armed on the ground, take-off refused: disarm and stop here.
    failsafe_ = "takeoff_failed";
    cmd_.reset();
    transition(State::kDisarming, "take-off " + describe(st));
    return;
  }
  const auto& pos = fc.state().position;
  if (!pos || pos->z() < surface_z_ + leg.takeoff_altitude - params_.takeoff_tolerance_m) return;
  // The flight path: here, the route, then above the landing point at the hand-over height.
  // A trajectory starts where the take-off climb is going (the autopilot is still climbing
  // the last take-off_tolerance_m, and reaches it before the first set-point acts).
  carrot_path_ = {params_.flight_follower == FlightFollower::kTrajectory
                      ? core::Vec3(pos->x(), pos->y(), surface_z_ + leg.takeoff_altitude)
                      : *pos};
  for (const auto& w : leg.route)
    carrot_path_.push_back(w);
  const core::Vec3 handover = leg.target + core::Vec3(0, 0, params_.land_handover_height_m);
  if ((carrot_path_.back() - handover).norm() > 1e-3) carrot_path_.push_back(handover);
  startFollowing();
  reports_[goal_index_].predicted_air_j +=
      predictor_.flightJ(leg.takeoff_altitude, {carrot_path_.begin(), carrot_path_.end()},
                         arrival_xy_ < params_.arrival_xy_m);
  transition(State::kFlying, "reached take-off altitude");
  deadline_ = motionDeadline(predictor_.routeTime(carrot_path_, true));
  sendSetpoint();
}

double Executive::landingSlack(const core::Vec3& spot, double top_z) const {
  // Occupied voxels (the ground excepted) around the descent column from the spot up to top_z:
  // the horizontal gap from the column's axis to the nearest voxel face, less the airframe's
  // circumscribed radius (any yaw).
  const auto& tree = ctx_.maps->occupancy.tree();
  const double reach = profile_.uas.circumscribedRadius() + params_.precise_arrival_room_m + 0.05;
  const double floor = ctx_.maps->occupancy.resolution();
  const octomap::point3d lo(float(spot.x() - reach - floor), float(spot.y() - reach - floor),
                            float(spot.z() + floor));
  const octomap::point3d hi(float(spot.x() + reach + floor), float(spot.y() + reach + floor),
                            float(top_z));
  double gap = reach;
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    const double dx = std::max(0.0, std::abs(it.getX() - spot.x()) - h);
    const double dy = std::max(0.0, std::abs(it.getY() - spot.y()) - h);
    gap = std::min(gap, std::hypot(dx, dy));
  }
  return gap - profile_.uas.circumscribedRadius();
}

void Executive::startFollowing() {
  carrot_length_ = 0.0;
  for (std::size_t i = 1; i < carrot_path_.size(); ++i)
    carrot_length_ += (carrot_path_[i] - carrot_path_[i - 1]).norm();
  carrot_s_ = 0.0;
  carrot_last_s_ = now();
  arrival_xy_ = params_.arrival_xy_m;
  arrival_speed_ = params_.arrival_speed_mps;
  if (params_.flight_follower == FlightFollower::kTrajectory) {
    // Precision where the landing spot needs it: the LAND hand-over waits for the sway to settle
    // within precise_arrival_xy_m when the airframe has little room there.
    const core::Vec3& spot = legs_[leg_index_].target;
    if (landingSlack(spot, carrot_path_.back().z()) < params_.precise_arrival_room_m) {
      arrival_xy_ = params_.precise_arrival_xy_m;
      arrival_speed_ = params_.precise_arrival_speed_mps;
    }
    traj_ = control::FlightTrajectory(carrot_path_, flightTrajectoryLimits(profile_.air, params_),
                                      params_.trajectory_corner_deviation_m);
    traj_start_ = now();
    carrot_length_ = traj_.length();  // its corners are rounded: shorter than the polyline
  }
}

void Executive::sendSetpoint() {
  if (params_.flight_follower == FlightFollower::kTrajectory) {
    const double t = now() - traj_start_;
    const auto sp = control::compensatedSetpoint(
        traj_, t,
        {params_.fc_pose_delay_s, params_.fc_velocity_delay_s, params_.fc_attitude_lag_s});
    ctx_.fc->followSetpoint({sp.position, sp.velocity, sp.acceleration, std::nullopt});
    // The set-point acts one latency later: where the vehicle is to be now.
    carrot_sent_ = traj_.at(t - params_.fc_latency_s).position;
    return;
  }
  sendCarrot();
}

void Executive::advanceSetpoint() {
  if (params_.flight_follower == FlightFollower::kTrajectory) {
    carrot_s_ = traj_.arcLengthAt(now() - traj_start_);
    return;
  }
  const double dt = now() - carrot_last_s_;
  carrot_last_s_ = now();
  // Advance the carrot at the speed of the segment it is on.
  double s = carrot_s_;
  for (std::size_t i = 1; i < carrot_path_.size(); ++i) {
    const double len = (carrot_path_[i] - carrot_path_[i - 1]).norm();
    if (s < len) {
      const double v =
          len / std::max(1e-6, predictor_.segmentTime(carrot_path_[i - 1], carrot_path_[i]));
      carrot_s_ = std::min(carrot_length_, carrot_s_ + v * dt);
      break;
    }
    s -= len;
  }
}

void Executive::sendCarrot() {
  // Walk carrot_s_ metres along the path; each segment at its own speed (EnergyPredictor).
  double s = carrot_s_;
  for (std::size_t i = 1; i < carrot_path_.size(); ++i) {
    const core::Vec3 d = carrot_path_[i] - carrot_path_[i - 1];
    const double len = d.norm();
    if (s <= len || i + 1 == carrot_path_.size()) {
      const double f = len > 1e-9 ? std::min(1.0, s / len) : 1.0;
      carrot_sent_ = carrot_path_[i - 1] + f * d;
      ctx_.fc->goTo(*carrot_sent_, std::nullopt);
      return;
    }
    s -= len;
  }
  carrot_sent_ = carrot_path_.back();
  ctx_.fc->goTo(*carrot_sent_, std::nullopt);
}

std::optional<core::Vec3> Executive::reference() const {
  switch (state_) {
    case State::kDriving:
      return drive_target_;
    case State::kFlying:
    case State::kLanding:
      return carrot_sent_;
    case State::kHolding:
      return hold_in_air_ ? hold_point_ : std::nullopt;
    default:
      return std::nullopt;
  }
}

std::optional<double> Executive::obstacleTopAhead() const {
  // Occupied voxels (known, not unknown: the paper's flight goes through unexplored air) within
  // the UAS sphere + margin of the carrot path between the carrot and look-ahead metres on.
  const double r = profile_.uas.boundingSphereRadius() + params_.flight_obstacle_margin_m;
  std::vector<std::pair<core::Vec3, core::Vec3>> segs;
  double s = 0.0, from = std::max(0.0, carrot_s_ - params_.carrot_lookahead_m);
  const double to = carrot_s_ + params_.flight_check_ahead_m;
  // The last segment is the descent to the hand-over point above the landing spot, which the
  // planner chose with its own clearance; a wall next to it is not across the route.
  for (std::size_t i = 1; i + 1 < carrot_path_.size() && s < to; ++i) {
    const core::Vec3 a = carrot_path_[i - 1], b = carrot_path_[i];
    const double len = (b - a).norm();
    if (s + len > from && len > 1e-9) {
      const double u0 = std::clamp((from - s) / len, 0.0, 1.0);
      const double u1 = std::clamp((to - s) / len, 0.0, 1.0);
      segs.emplace_back(a + u0 * (b - a), a + u1 * (b - a));
    }
    s += len;
  }
  std::optional<double> top;
  for (const auto& [a, b] : segs) {
    if (const auto t = knownObstacleTop(a, b, r, false)) top = top ? std::max(*top, *t) : *t;
  }
  return top;
}

std::optional<double> Executive::knownObstacleTop(const core::Vec3& a, const core::Vec3& b,
                                                  double r, bool whole_column) const {
  const auto& tree = ctx_.maps->occupancy.tree();
  core::Vec3 lo = a.cwiseMin(b) - core::Vec3::Constant(r);
  core::Vec3 hi = a.cwiseMax(b) + core::Vec3::Constant(r);
  if (whole_column) {
    lo.z() = ctx_.maps->costmap.groundHeight() - 1.0;
    hi.z() = params_.flight_ceiling_m;
  }
  const octomap::point3d ol(float(lo.x()), float(lo.y()), float(lo.z()));
  const octomap::point3d oh(float(hi.x()), float(hi.y()), float(hi.z()));
  const core::Vec3 ab = whole_column ? core::Vec3(b.x() - a.x(), b.y() - a.y(), 0.0) : b - a;
  std::optional<double> top;
  for (auto it = tree.begin_leafs_bbx(ol, oh), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    core::Vec3 c(it.getX(), it.getY(), it.getZ());
    if (whole_column) c.z() = a.z();
    const double u =
        ab.squaredNorm() > 1e-12 ? std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    if ((a + u * ab - c).norm() > r + 0.5 * it.getSize()) continue;
    const double z = it.getZ() + 0.5 * it.getSize();
    top = top ? std::max(*top, z) : z;
  }
  return top;
}

bool Executive::rerouteOverObstacle(double top_z) {
  const std::optional<core::Vec3> pos = ctx_.fc->state().position;
  if (!pos) return false;
  const double r = profile_.uas.boundingSphereRadius() + params_.flight_obstacle_margin_m;
  const double z_up = top_z + r + params_.flight_obstacle_margin_m;
  if (z_up > params_.flight_ceiling_m) return false;
  // Climb where it is, go on at z_up over the rest of the route, keep the final descent point.
  std::vector<core::Vec3> path = {*pos, {pos->x(), pos->y(), std::max(pos->z(), z_up)}};
  double s = 0.0;
  for (std::size_t i = 1; i < carrot_path_.size(); ++i) {
    s += (carrot_path_[i] - carrot_path_[i - 1]).norm();
    if (s <= carrot_s_) continue;
    core::Vec3 w = carrot_path_[i];
    if (i + 1 < carrot_path_.size())
      w.z() = std::max(w.z(), z_up);
    else
      path.push_back({w.x(), w.y(), std::max(w.z(), z_up)});  // above the landing point
    path.push_back(w);
  }
  carrot_path_ = path;
  // A new trajectory from rest where the vehicle is: the autopilot's shaping takes up the
  // difference (jerk-limited), as it did for the carrot's jump.
  startFollowing();
  deadline_ = std::max(deadline_, motionDeadline(predictor_.routeTime(carrot_path_, true)));
  return true;
}

void Executive::tickFlying() {
  if (map_changed_) {
    // The camera sees ahead in the air too: an obstacle that appeared across the route.
    map_changed_ = false;
    if (const auto top = obstacleTopAhead()) {
      if (rerouteOverObstacle(*top)) {
        log_.push_back({now(), state_, state_,
                        "re-planned: obstacle across the flight route (top " +
                            std::to_string(*top) + " m): climbing over it"});
      } else {
        landNow("flight_blocked", "obstacle across the flight route, too high to climb over");
        return;
      }
    }
  }
  advanceSetpoint();
  sendSetpoint();
  const auto& fs = ctx_.fc->state();
  // Arrival from the autopilot's position, or from our localization when the link is lost.
  std::optional<core::Vec3> pos = fs.position;
  core::Vec3 vel = fs.velocity;
  if (!fs.connected && pose_) pos = pose_->pose.position, vel = pose_->velocity;
  if (carrot_s_ < carrot_length_ || !pos) return;
  // The trajectory's last set-points take effect one latency after they are sent: until then
  // the autopilot is still flying it, whatever it reports now.
  if (params_.flight_follower == FlightFollower::kTrajectory &&
      now() - traj_start_ < traj_.duration() + params_.fc_latency_s)
    return;
  const core::Vec3 err = *pos - carrot_path_.back();
  if (err.head<2>().norm() > arrival_xy_ || std::abs(err.z()) > params_.arrival_z_m ||
      vel.norm() > arrival_speed_)
    return;
  cmd_ = ctx_.fc->land();
  land_sent_ = true;
  transition(State::kLanding, "arrived above the landing point");
}

double Executive::surfaceHeightUnder(const core::Vec3& p) const {
  const auto& map = ctx_.maps->costmap.costmap();
  int mx = 0, my = 0;
  if (!map.worldToMap(p.x(), p.y(), mx, my)) return p.z();
  const float z = map.elevation(mx, my);
  return std::isfinite(z) ? static_cast<double>(z) : p.z();
}

void Executive::tickLanding() {
  auto& fc = *ctx_.fc;
  const auto& fs = fc.state();
  if (cmd_) {
    const auto st = fc.commandStatus(*cmd_);
    if (st.done() && !st.ok()) {
      cmd_ = fc.setLandMode();  // NAV_LAND refused or lost: LAND mode instead
      log_.push_back({now(), state_, state_, "land " + describe(st) + ": LAND mode"});
      if (!fs.connected) cmd_.reset();
    }
  }
  if (!fs.connected) {
    // LAND went out anyway (a link may fail one way). Without the autopilot's landed state,
    // confirm the touchdown from localization: at the surface and still. Otherwise the deadline
    // turns this into holding-and-report.
    if (!pose_) return;
    const core::Vec3 p = pose_->pose.position;
    const double surface = surfaceHeightUnder(p);
    const bool down = p.z() - surface < 0.1 && pose_->velocity.norm() < 0.05;
    if (!down) {
      still_since_.reset();
      return;
    }
    if (!still_since_) still_since_ = now();
    if (now() - *still_since_ < 2.0) return;
    abort(failsafe_.empty() ? "fc_link_lost" : failsafe_,
          "landed (confirmed by localization; no autopilot link)");
    return;
  }
  if (fs.landed != robot::LandedState::kOnGround) return;
  cmd_.reset();
  cmd_stage_ = 0;
  transition(State::kDisarming, "landed");
}

void Executive::tickDisarming() {
  auto& fc = *ctx_.fc;
  if (fc.state().armed) {
    if (!cmd_ || fc.commandStatus(*cmd_).done()) {
      if (cmd_ && !fc.commandStatus(*cmd_).ok() && cmd_stage_ > 0) return;  // wait; timeout
      cmd_ = fc.disarm();
      cmd_stage_ = 1;
    }
    return;
  }
  cmd_.reset();
  if (!failsafe_.empty()) {
    abort(failsafe_, "on the ground and disarmed after the failsafe");
    return;
  }
  ++leg_index_;
  startNextLeg("disarmed at the landing point");
}

void Executive::tickHolding() {
  if (hold_in_air_) {
    if (hold_point_) ctx_.fc->goTo(*hold_point_, std::nullopt);
    if (now() >= hold_until_)
      landNow(failsafe_, "held " + std::to_string(params_.air_hold_before_land_s) +
                             " s without localization: landing");
    return;
  }
  stopWheels();
  if (now() >= hold_until_)
    abort(failsafe_.empty() ? "hold_timeout" : failsafe_, "localization did not recover");
}

}  // namespace morphnav::mission
