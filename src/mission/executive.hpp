#pragma once
// The mission executive: an explicit state machine that takes the robot through its goals
// (idle -> planning -> driving | morphing -> arming -> taking off -> flying -> landing ->
// disarming -> ... -> done), logging every transition with its reason. It reaches the robot only
// through robot::FlightController, robot::BaseController and robot::Localization, plus the map
// stack and the planners; time comes only from a core::Clock. Every state has a timeout.
//
// The owner pumps the three interfaces (update()) and calls tick() every params.tick_s.
//
//   Executive exec({&clock, &fc, &base, &loc, &profile, &maps, &mm}, Policy::kGroundFirst);
//   exec.start(scenario.goals);
//   while (!exec.finished()) { step the world and drivers; if (due) exec.tick(); }

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/dwa_local_planner.hpp"
#include "control/flight_trajectory.hpp"
#include "core/clock.hpp"
#include "mapping/scenario_maps.hpp"
#include "mission/energy_prediction.hpp"
#include "mission/mission_types.hpp"
#include "planning/grid_astar.hpp"
#include "planning/multimodal_planner.hpp"
#include "planning/replan_policy.hpp"
#include "robot/base_controller.hpp"
#include "robot/flight_controller.hpp"
#include "robot/localization.hpp"
#include "world/scenario.hpp"

namespace morphnav::mission {

struct ExecutiveContext {
  const core::Clock* clock = nullptr;
  robot::FlightController* fc = nullptr;
  robot::BaseController* base = nullptr;
  robot::Localization* localization = nullptr;
  const robot::RobotProfile* profile = nullptr;
  /// What the robot knows of the world: a given map or the live one (mapping::LiveMap), which
  /// the owner updates in place between ticks and then calls notifyMapChanged().
  const mapping::ScenarioMaps* maps = nullptr;
  const planning::MultiModalPlanner* multimodal = nullptr;  ///< required for energy-optimal
};

/// One step of the plan for the current goal.
struct Leg {
  enum class Kind { kDrive, kMorph, kFly } kind = Kind::kDrive;
  core::Vec3 target = core::Vec3::Zero();  ///< drive: end point; fly: landing point
  robot::LocomotionMode morph_to = robot::LocomotionMode::kGround;
  double takeoff_altitude = 0.0;  ///< fly: above the take-off surface
  std::vector<core::Vec3> route;  ///< fly: air waypoints after the take-off climb

  static Leg drive(const core::Vec3& to) { return make(Kind::kDrive, to); }
  static Leg morph(const core::Vec3& at, robot::LocomotionMode m) {
    Leg l = make(Kind::kMorph, at);
    l.morph_to = m;
    return l;
  }
  static Leg fly(const core::Vec3& land_at) { return make(Kind::kFly, land_at); }

 private:
  static Leg make(Kind k, const core::Vec3& t) {
    Leg l;
    l.kind = k;
    l.target = t;
    return l;
  }
};

class Executive {
 public:
  Executive(ExecutiveContext ctx, Policy policy, ExecutiveParams params = {});

  void start(std::vector<world::Waypoint> goals);
  /// One control cycle.
  void tick();
  /// The map changed (re-plan hook): the current ground path is re-checked and re-planned.
  void notifyMapChanged(const std::string& why);

  bool finished() const { return state_ == State::kDone || state_ == State::kAborted; }
  State state() const { return state_; }
  Policy policy() const { return policy_; }
  const ExecutiveParams& params() const { return params_; }
  const std::vector<Transition>& transitions() const { return log_; }
  const std::vector<GoalReport>& goals() const { return reports_; }
  /// "success" | "aborted:<reason>" | "failed:<reason>" (empty while running).
  const std::string& outcome() const { return outcome_; }
  int morphCount() const { return morphs_; }
  // For logs and reports (read-only views of the plan being executed).
  /// The legs planned for the current goal, and the index of the one being executed.
  const std::vector<Leg>& legs() const { return legs_; }
  std::size_t legIndex() const { return leg_index_; }
  /// The grid A* path of the drive leg being executed (map x-y), empty when not driving.
  const std::vector<core::Vec2>& drivePath() const { return drive_path_; }
  /// The path the flight setpoints walk along (take-off altitude, route, hand-over point above
  /// the landing spot), empty before the first take-off; LAND then descends to the leg's target.
  const std::vector<core::Vec3>& flightPath() const { return carrot_path_; }
  /// What the robot is told to reach now: the flight setpoint last sent (flying, landing) or
  /// the drive leg's end point (driving); nullopt in the other states.
  std::optional<core::Vec3> reference() const;

 private:
  double now() const { return ctx_.clock->now(); }
  void transition(State to, const std::string& reason);
  void abort(const std::string& reason, const std::string& detail);
  void failGoal(const std::string& reason, const std::string& detail);
  bool airborne() const;
  void noteMode(const char* word);
  void trackDistance();
  // Failsafes, checked every tick before the state's own step; true = handled this tick.
  bool checkFailsafes();
  bool checkLocalization();
  void enterLocalizationHold(const std::string& failsafe, const std::string& why);
  void landNow(const std::string& failsafe, const std::string& why);
  // Planning.
  void planCurrentGoal();
  /// The paper's policy. `energy_takeoff_spot`: when it flies, take off from
  /// takeoffSpotToward() instead of the nearest spot with room (energy-optimal's fallback).
  bool planGroundFirst(std::string& why, bool energy_takeoff_spot = false);
  bool planEnergyOptimal(std::string& why);
  /// The fixed-height straight flight from `from` (x-y) to `goal`, at the paper's height or
  /// higher where known obstacles under the line need it (the UAS sphere + margin above them);
  /// `lowest`: at the lowest such height (energy-optimal's fallback). nullopt, with `blocked`
  /// saying why, when the climb or the descent meets a known obstacle (a roof) or the height
  /// would pass the flight ceiling.
  std::optional<Leg> flyLegTo(const core::Vec3& goal, const core::Vec3& from, bool lowest,
                              std::string& blocked) const;
  /// Deadline of a drive or flight expected to take `expected_s`: motion_timeout_factor x it +
  /// motion_timeout_margin_s from now.
  double motionDeadline(double expected_s) const;
  bool mapHasUnknown() const;  ///< any costmap cell not yet seen (a map being built)
  /// Where to morph to the UAS near `here`: here when the costmap has room for the UAS
  /// configuration, else the nearest cell with room within morph_search_radius_m; nullopt: none.
  std::optional<core::Vec3> morphSpotNear(const core::Vec3& here) const;
  /// The take-off spot for the fixed-height straight flight to `goal` that costs least: of the
  /// seen cells reachable from `here` with room to morph, the one minimising
  /// c_g x drive length + f x flight length to the goal (the energy model's level costs; the
  /// climb, the descent and the two morphs are the same from every spot). nullopt: none.
  std::optional<core::Vec3> takeoffSpotToward(const core::Vec3& here, const core::Vec3& goal) const;
  /// The Dijkstra behind both: `goal` null = nearest spot within the search radius.
  std::optional<core::Vec3> searchMorphSpot(const core::Vec3& here, const core::Vec3* goal) const;
  /// Legs of the paper's flight: (drive to `spot`, morph,) fly; `spot` nullopt: the nearest
  /// spot with room to here (morphSpotNear), or here.
  /// `lowest`: flyLegTo's lowest cruise height (energy-optimal's fallback). False (no legs
  /// added, `why` extended) when flyLegTo refuses the flight.
  bool appendFlightLegs(const core::Vec3& goal, std::optional<core::Vec3> spot, bool lowest,
                        std::string& why);
  void startNextLeg(const std::string& reason);
  void goalReached();
  // Ground (executive_ground.cpp).
  bool startDriving(const core::Vec3& target, std::string& why);
  void tickDriving();
  void stopWheels();
  void tickMorph();
  bool replanGround(planning::ReplanReason reason);
  // Air (executive_air.cpp).
  void tickArming();
  void tickTakingOff();
  void tickFlying();
  void tickLanding();
  void tickDisarming();
  void tickHolding();
  /// (Re)starts following carrot_path_ from its first point: the trajectory or the carrot.
  void startFollowing();
  /// Room (m) the airframe has around the vertical descent to `spot`, below `top_z`, beyond its
  /// circumscribed radius: the horizontal gap to the nearest known occupied voxel (not the
  /// ground), capped at precise_arrival_room_m + 0.05.
  double landingSlack(const core::Vec3& spot, double top_z) const;
  /// Progress along the path (carrot_s_), then the set-point for now.
  void advanceSetpoint();
  void sendSetpoint();
  void sendCarrot();
  /// Top (m) of the known-occupied voxels within the UAS sphere of the route ahead, if any.
  std::optional<double> obstacleTopAhead() const;
  /// Top (m) of the known-occupied voxels within `r` of segment a-b; `whole_column`: within `r`
  /// of it in x-y, at any height from 1 m below the ground up to the flight ceiling.
  std::optional<double> knownObstacleTop(const core::Vec3& a, const core::Vec3& b, double r,
                                         bool whole_column) const;
  bool rerouteOverObstacle(double top_z);

  ExecutiveContext ctx_;
  Policy policy_;
  ExecutiveParams params_;
  robot::RobotProfile profile_;
  robot::EnergyModel energy_;
  EnergyPredictor predictor_;

  State state_ = State::kIdle;
  double state_since_ = 0.0, deadline_ = 0.0;
  std::vector<Transition> log_;
  std::string outcome_;
  std::vector<world::Waypoint> goal_list_;
  std::vector<GoalReport> reports_;
  std::size_t goal_index_ = 0;
  std::vector<Leg> legs_;
  std::size_t leg_index_ = 0;
  int morphs_ = 0;
  int goal_replans_ = 0;  ///< re-plans of the current goal (blocked path, map change)

  // Localization bookkeeping.
  std::optional<robot::PoseEstimate> pose_;
  std::optional<double> still_since_;  ///< touchdown confirmation without the autopilot
  /// Elevation of the drivable surface under p (costmap), or p.z() when there is none.
  double surfaceHeightUnder(const core::Vec3& p) const;
  std::optional<robot::PoseEstimate> last_good_;
  std::optional<core::Vec3> prev_pos_;
  double loc_bad_since_ = -1e9;
  bool loc_ok_ = true;
  std::string failsafe_;  ///< active failsafe (mission ends aborted after the safe state)

  // Ground.
  planning::GridAStar astar_;
  planning::ReplanPolicy replan_;
  std::unique_ptr<control::FootprintChecker> footprint_;
  std::unique_ptr<control::DwaLocalPlanner> dwa_;
  std::vector<core::Vec2> drive_path_;
  core::Vec3 drive_target_ = core::Vec3::Zero();
  bool map_changed_ = false;
  double drive_pred_length_ = 0.0;  ///< planned length of what was driven (re-plans included)
  control::LocalPlanStatus last_local_status_ = control::LocalPlanStatus::kFollowing;
  double stuck_since_ = -1.0;  ///< since when no local command is valid (< 0: not stuck)
  bool stuck_replanned_ = false;

  // Morph.
  std::optional<robot::CommandTicket> morph_ticket_;
  int morph_attempts_ = 0;

  // Air.
  std::optional<robot::CommandTicket> cmd_;
  int cmd_stage_ = 0;
  double surface_z_ = 0.0;  ///< take-off surface height
  std::vector<core::Vec3> carrot_path_;
  std::optional<core::Vec3> carrot_sent_;  ///< the flight setpoint last sent (reference())
  double carrot_s_ = 0.0, carrot_length_ = 0.0;
  double carrot_last_s_ = 0.0;
  control::FlightTrajectory traj_;  ///< FlightFollower::kTrajectory: over carrot_path_
  double arrival_xy_ = 0.2, arrival_speed_ = 0.25;  ///< the LAND hand-over tolerances in use
  double traj_start_ = 0.0;
  bool land_sent_ = false;
  double hold_until_ = 0.0;
  bool hold_in_air_ = false;
  std::optional<core::Vec3> hold_point_;
};

}  // namespace morphnav::mission
