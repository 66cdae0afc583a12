#pragma once
// What a simulated run records for people to look at: `log.mcap` written while the run goes
// (Foxglove schemas, JSON encoding: poses and TF, world, plans coloured by mode, roadmap,
// occupancy cloud, costmap grid, executive transitions and state, battery, link statistics)
// and the data of `report.html` (DATA_FORMAT.md in web/report), kept in the RunResult.
//
// Sampling is on simulated time: poses, state and battery at `pose_rate_hz`; maps when they
// changed, at most every `map_period_s`; a plan whenever the executive's legs or drive path
// change. Cost on the demo: src/bridge/README.md ("What the log costs").

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bridge/mcap_writer.hpp"
#include "core/geometry.hpp"
#include "mapping/scenario_maps.hpp"
#include "mission/executive.hpp"
#include "planning/multimodal_planner.hpp"
#include "world/scenario.hpp"

namespace morphnav::stack {

struct RecorderParams {
  double pose_rate_hz = 10.0;
  double map_period_s = 2.0;
  double link_period_s = 1.0;
  double flush_period_s = 5.0;  ///< simulated seconds between chunk writes (a killed run's loss)
  std::size_t max_cloud_points = 60000;   ///< occupancy cloud, subsampled above this
  std::size_t max_roadmap_edges = 30000;  ///< roadmap drawn, subsampled above this
};

/// The ground truth and estimate of one sample.
struct RecorderSample {
  double t = 0.0;
  core::Pose3 truth;
  std::optional<core::Pose3> estimate;
  const char* mode = "ground";  ///< ground | air | transition
  double energy_j = 0.0, power_w = 0.0, soc = 0.0, voltage = 0.0;
};

/// Link counters at a time (MAVLink client, MCU host driver).
struct RecorderLinks {
  nlohmann::json mavlink, mcu;
};

class RunRecorder {
 public:
  /// `mcap_path` empty: no log file, report data only. Throws std::runtime_error when the log
  /// cannot be created.
  RunRecorder(const world::Scenario& scenario, const std::filesystem::path& mcap_path,
              RecorderParams params = {});
  ~RunRecorder();

  /// The world as the simulator has it (initial solids, and again after a change).
  void world(double t, const world::World& w);
  /// Called every simulation step; records what is due.
  void step(const RecorderSample& s, const mission::Executive& exec);
  /// The map the executive plans on, when it may have changed.
  /// `force`: now, whatever the period (the end of the run).
  void maps(double t, const mapping::ScenarioMaps& maps, bool changed, bool force = false);
  /// The roadmap the executive plans on, after each build; `mm` must outlive finish().
  void roadmap(double t, const planning::MultiModalPlanner& mm);
  bool linksDue(double t) const { return mcap_ && t + 1e-9 >= next_link_t_; }
  void links(double t, const RecorderLinks& l);
  /// Closes the log and returns the report data of this run (without the RunResult fields the
  /// caller adds: outcome, energies, timeline).
  nlohmann::json finish(double t, const mission::Executive& exec);

  /// What the log holds: {"messages", "schemas", "chunks", "topics": {topic: messages}}; null
  /// without a log.
  nlohmann::json logCounts() const;

 private:
  void logJson(std::uint16_t channel, double t, const nlohmann::json& msg);
  void plan(double t, const mission::Executive& exec);
  void trajectoryPiece(double t, const core::Vec3& p, bool last);
  void logRoadmap(double t, bool force);
  using EdgeLists = std::array<std::vector<std::pair<std::uint32_t, std::uint32_t>>, 2>;
  EdgeLists roadmapEdges(const planning::Roadmap& rm) const;  ///< [ground, air]
  nlohmann::json roadmapJson() const;
  std::uint16_t channel(const std::string& topic, const std::string& schema_name);

  const world::Scenario& scenario_;
  RecorderParams params_;
  std::unique_ptr<bridge::McapWriter> mcap_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
  double next_pose_t_ = 0.0, next_map_t_ = 0.0, next_link_t_ = 0.0, next_flush_t_ = 5.0;
  bool map_pending_ = true;
  std::size_t transitions_logged_ = 0;
  // Report data.
  nlohmann::json traj_, est_, plans_ = nlohmann::json::array(), roadmap_ = nullptr,
                              occupancy_ = nullptr, world_ = nullptr;
  std::vector<core::Vec3> piece_;  ///< executed path since the last /trajectory message
  double next_piece_t_ = 1.0;
  int pieces_ = 0;
  const planning::MultiModalPlanner* roadmap_src_ = nullptr;
  bool roadmap_pending_ = false;
  double next_roadmap_t_ = 0.0;
  double cpu_ms_ = 0.0;   ///< CPU of the mission thread spent recording (logCounts)
  std::string plan_key_;  ///< the legs of the last plan recorded, to see a new one
  core::Vec3 plan_start_ = core::Vec3::Zero();
  std::map<std::size_t, std::vector<core::Vec2>> drive_paths_;  ///< leg -> its A* path
};

}  // namespace morphnav::stack
