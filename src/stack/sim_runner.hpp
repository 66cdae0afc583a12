#pragma once
// One simulated mission, wired the way the real robot is: sim::Simulation + SimArduCopter on
// loopback UDP <-> the real ArduPilotClient; the simulated MCU firmware on a real pty <-> the
// real MCU host driver over a SerialPort; SimPoseLocalization from ground truth. Everything is
// stepped on the simulation's SimClock in one thread: far faster than real time, deterministic
// for a seed.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mapping/scenario_maps.hpp"
#include "mission/executive.hpp"
#include "planning/multimodal_planner.hpp"
#include "stack/flight_tracking.hpp"
#include "stack/online_map.hpp"
#include "stack/sim_pose_localization.hpp"
#include "stack/slam_localization.hpp"
#include "world/scenario.hpp"

namespace morphnav::stack {

using mission::ExecutiveParams;
using mission::GoalReport;
using mission::Policy;
using mission::Transition;

/// Injected faults. Times are simulated seconds; `*_after_takeoff` count from the first
/// take-off.
struct FaultSpec {
  std::optional<double> fc_mute_after_takeoff;  ///< the autopilot stops sending (link lost)
  std::optional<double> fc_drop_acks_at;        ///< the autopilot stops acknowledging
  std::optional<double> mcu_cut_at;             ///< the serial line is cut both ways
  std::optional<double> loc_drop_at;            ///< localization stops updating
  std::optional<double> loc_drop_after_takeoff;
  std::optional<double> loc_jump_at;   ///< localization jumps by 1 m
  std::optional<double> loc_reset_at;  ///< a 5 cm correction with a reset (a loop closure)
  std::optional<double> battery_soc;   ///< initial state of charge, 0..1
  std::optional<int> jam_joint;        ///< this joint ignores its targets (morph failure)
  bool empty() const;
};
/// "fc_mute@air+5,mcu_cut@20,loc_drop@10,loc_drop@air+3,loc_jump@12,loc_reset@12,battery=0.19,
/// jam_joint=0,fc_drop_acks@30". Throws std::invalid_argument naming the bad item.
FaultSpec parseFaultSpec(const std::string& text);

/// Maps and planners of one scenario, shared by the runs of several policies.
class MissionWorld {
 public:
  explicit MissionWorld(world::Scenario scenario);
  const world::Scenario& scenario() const { return scenario_; }
  const mapping::ScenarioMaps& maps() const { return *maps_; }
  /// Built on first use (the roadmap takes a fraction of a second).
  const planning::MultiModalPlanner& multimodal();

 private:
  world::Scenario scenario_;
  std::unique_ptr<mapping::ScenarioMaps> maps_;
  std::unique_ptr<planning::MultiModalPlanner> mm_;
};

/// What the executive plans on.
enum class MapSource {
  kGiven,   ///< the scenario's geometry, known before the start (mapping::buildScenarioMaps)
  kOnline,  ///< built from the robot's camera while it moves, starting empty (OnlineMap)
};

/// Onboard compute of one run, CPU ms of the mission thread (the simulator's own work, camera
/// rendering included, is not in it).
struct StageTimes {
  double slam_ms = 0.0;        ///< SLAM front end + back end
  double map_insert_ms = 0.0;  ///< OctoMap insertion of the depth frames
  double map_layers_ms = 0.0;  ///< costmap / surfaces / distance field updates
  double roadmap_ms = 0.0;     ///< MM-PRM build on the empty map + repairs
  double executive_ms = 0.0;   ///< executive ticks (ground and multi-modal planning included)
  int camera_frames = 0;
  /// Onboard CPU between successive camera frames (all stages), ms: its distribution is what
  /// has to fit the frame period.
  std::vector<float> per_frame_ms;
};

/// The live map at the end of a kOnline run, and what it did.
struct OnlineMapReport {
  OnlineMapStats stats;
  int roadmap_rebuilds = 0;  ///< MM-PRM rebuilt on the live map before a plan
  std::size_t occupied_voxels = 0, free_voxels = 0;
  /// Map quality against the scenario's geometry (the given costmap): of its lethal cells, how
  /// many the live map has lethal too; and seen live lethal cells that are free in the given map.
  std::size_t lethal_cells_truth = 0, lethal_cells_seen = 0, lethal_cells_false = 0;
};

struct GoalResult {
  GoalReport report;
  double measured_j = 0.0;  ///< battery energy from the previous goal to this one
};

struct RunResult {
  std::string policy;
  std::string scenario;
  std::string outcome;
  std::vector<GoalResult> goals;
  std::vector<Transition> transitions;
  int morphs = 0;
  double measured_ground_j = 0.0, measured_air_j = 0.0, measured_transition_j = 0.0;
  double predicted_ground_j = 0.0, predicted_air_j = 0.0, predicted_transition_j = 0.0;
  int collisions = 0;
  std::vector<std::string> sim_failures;  ///< collision / fall / hard landing events
  FlightTracking flight;                  ///< flight path and landing errors on ground truth
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::string trajectory_csv;
  std::string slam_csv;  ///< per camera frame, with Perception::kSlam (SlamLocalization::traceCsv)
  std::optional<SlamAccuracy> slam;           ///< with Perception::kSlam
  std::optional<OnlineMapReport> online_map;  ///< with MapSource::kOnline
  /// Map changes the executive was told of (kOnline), and its re-plans by cause.
  int map_changes = 0;
  StageTimes stages;
  slam::SlamStats slam_stats;
  // Ground truth at the end (after 2 s of settling): where the safe state left the robot.
  core::Vec3 final_position = core::Vec3::Zero();
  double final_speed = 0.0;
  bool final_landed = true;
  bool final_armed = false;
  std::optional<robot::LocomotionMode> final_configuration;
  /// What report.html shows of this run beyond the fields above (RunRecorder::finish: world,
  /// trajectory at 10 Hz with the reference, estimate, plans, roadmap, occupancy).
  nlohmann::json report;
  /// What log.mcap holds (RunRecorder::logCounts), null without one.
  nlohmann::json log;
  double measuredTotal() const {
    return measured_ground_j + measured_air_j + measured_transition_j;
  }
  double predictedTotal() const {
    return predicted_ground_j + predicted_air_j + predicted_transition_j;
  }
};

/// Where the executive's pose comes from.
enum class Perception {
  kTruth,  ///< ground truth (+ optional noise), 30 Hz
  kSlam,   ///< the SLAM on the simulated D455 + IMU, at the camera's rate
};

/// A solid that appears in the simulated world at a time (a world that changes under the
/// robot's plan). Neither map source is told: only the camera can see it (--map online).
struct WorldChange {
  double at_s = 0.0;
  world::Solid solid;
  bool after_takeoff = false;  ///< at_s counts from the first take-off (not placed if none)
};

struct RunOptions {
  Policy policy = Policy::kGroundFirst;
  Perception perception = Perception::kTruth;
  MapSource map = MapSource::kGiven;
  OnlineMapParams online;
  int camera_width = 0, camera_height = 0;  ///< kSlam: 0 = the profile's
  std::uint64_t seed = 1;
  FaultSpec faults;
  std::vector<WorldChange> world_changes;
  ExecutiveParams executive;
  double localization_sigma_m = 0.0;
  double time_limit_s = 1800.0;  ///< simulated; a mission still running then has failed
  /// The MCAP log written while the run goes (run directory's log.mcap); empty: none.
  std::filesystem::path log_path;
};

RunResult runSimMission(MissionWorld& world, const RunOptions& options);

}  // namespace morphnav::stack
