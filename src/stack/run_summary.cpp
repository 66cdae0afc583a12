#include "stack/run_summary.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "stack/run_report.hpp"

namespace morphnav::stack {

nlohmann::json transitionsJson(const std::vector<Transition>& log) {
  nlohmann::json trans = nlohmann::json::array();
  for (const auto& t : log)
    trans.push_back({{"t", t.time_s},
                     {"from", std::string(stateName(t.from))},
                     {"to", std::string(stateName(t.to))},
                     {"reason", t.reason}});
  return trans;
}

nlohmann::json modeEnergyJson(double ground, double air, double transition) {
  return {{"ground", ground}, {"air", air}, {"transition", transition}};
}

nlohmann::json flightTrackingJson(const FlightTracking& f) {
  nlohmann::json flights = nlohmann::json::array();
  for (const auto& r : f.flights)
    flights.push_back({{"start_s", r.start_s},
                       {"max_path_deviation_m", r.max_path_deviation_m},
                       {"rms_path_deviation_m", r.rms_path_deviation_m},
                       {"takeoff_overshoot_m", r.takeoff_overshoot_m},
                       {"end_overshoot_m", r.end_overshoot_m},
                       {"hold_z_pp_m", r.hold_z_pp_m},
                       {"hold_yaw_pp_rad", r.hold_yaw_pp_rad},
                       {"landing_error_m", r.landing_error_m ? nlohmann::json(*r.landing_error_m)
                                                             : nlohmann::json()}});
  return {{"flights", flights},
          {"samples", f.samples},
          {"max_path_deviation_m", f.max_path_deviation_m},
          {"rms_path_deviation_m", f.rms_path_deviation_m},
          {"path_samples", f.path_samples},
          {"takeoff_overshoot_m", f.takeoff_overshoot_m},
          {"landing_errors_m", f.landing_errors_m},
          {"max_landing_error_m", f.maxLandingError()},
          {"min_horizontal_clearance_m", f.min_horizontal_clearance_m
                                             ? nlohmann::json(*f.min_horizontal_clearance_m)
                                             : nlohmann::json()}};
}

nlohmann::json summaryJson(const RunResult& r) {
  nlohmann::json goals = nlohmann::json::array();
  for (const auto& g : r.goals) {
    goals.push_back({{"name", g.report.name},
                     {"reached", g.report.reached},
                     {"modes", g.report.modes},
                     {"energy_j", g.measured_j},
                     {"predicted_j", g.report.predictedTotal()},
                     {"distance_m",
                      {{"ground", g.report.distance_ground_m}, {"air", g.report.distance_air_m}}}});
  }
  const nlohmann::json trans = transitionsJson(r.transitions);
  const double pred = r.predictedTotal(), meas = r.measuredTotal();
  nlohmann::json doc = {
      {"scenario", r.scenario},
      {"policy", r.policy},
      {"goals", goals},
      {"energy_j",
       {{"predicted", pred},
        {"measured", meas},
        {"error_pct", meas > 0 ? 100.0 * (pred - meas) / meas : 0.0},
        {"by_mode", modeEnergyJson(r.measured_ground_j, r.measured_air_j, r.measured_transition_j)},
        {"predicted_by_mode",
         modeEnergyJson(r.predicted_ground_j, r.predicted_air_j, r.predicted_transition_j)}}},
      {"collisions", r.collisions},
      {"morphs", r.morphs},
      {"transitions", trans},
      {"sim_failures", r.sim_failures},
      {"flight_tracking", flightTrackingJson(r.flight)},
      {"sim_time_s", r.sim_time_s},
      {"wall_time_s", r.wall_time_s},
      {"outcome", r.outcome}};
  doc["perception"] = r.slam ? "slam" : "truth";
  if (r.slam) {
    // The SLAM against ground truth over the mission (body position, map frame = start frame,
    // no alignment), and its own counters.
    const auto& st = r.slam_stats;
    doc["slam"] = {{"frames", st.frames},
                   {"tracked_frames", st.tracked_frames},
                   {"tracking_losses", st.tracking_losses},
                   {"relocalizations", st.relocalizations},
                   {"bridged_frames", st.bridges},
                   {"gyro_rejected_frames", st.gyro_rejections},
                   {"loop_closures", st.loop_closures},
                   {"keyframes", st.keyframes},
                   {"error_rmse_m", r.slam->rmse_m},
                   {"error_max_m", r.slam->max_m},
                   {"ms_per_frame", r.slam->mean_ms}};
  }
  doc["map"] = r.online_map ? "online" : "given";
  if (r.online_map) {
    const auto& m = *r.online_map;
    doc["map_stats"] = {{"frames_seen", m.stats.frames_seen},
                        {"frames_inserted", m.stats.frames_inserted},
                        {"rays", m.stats.rays},
                        {"voxels_changed", m.stats.voxels_changed},
                        {"layer_updates", m.stats.layer_updates},
                        {"reanchors", m.stats.reanchors},
                        {"roadmap_rebuilds", m.roadmap_rebuilds},
                        {"occupied_voxels", m.occupied_voxels},
                        {"free_voxels", m.free_voxels},
                        {"lethal_cells_truth", m.lethal_cells_truth},
                        {"lethal_cells_seen", m.lethal_cells_seen},
                        {"lethal_cells_false", m.lethal_cells_false}};
  }
  // Re-plans with their causes, from the executive's log.
  nlohmann::json replans = nlohmann::json::array();
  for (const auto& t : r.transitions) {
    const bool ground = t.reason.rfind("re-planned: ", 0) == 0;
    const bool goal = t.to == mission::State::kPlanning && t.from != mission::State::kIdle &&
                      t.reason.find("re-planning") != std::string::npos;
    if (ground || goal)
      replans.push_back({{"t", t.time_s},
                         {"scope", ground ? "ground path" : "goal"},
                         {"cause", ground ? t.reason.substr(12) : t.reason}});
  }
  doc["replans"] = replans;
  doc["map_changes_notified"] = r.map_changes;
  if (!r.log.is_null()) doc["log"] = r.log;
  const auto& st = r.stages;
  const double frames = std::max(1, st.camera_frames);
  const double total =
      st.slam_ms + st.map_insert_ms + st.map_layers_ms + st.roadmap_ms + st.executive_ms;
  doc["compute_ms"] = {{"camera_frames", st.camera_frames},
                       {"total",
                        {{"slam", st.slam_ms},
                         {"map_insert", st.map_insert_ms},
                         {"map_layers", st.map_layers_ms},
                         {"roadmap", st.roadmap_ms},
                         {"executive", st.executive_ms},
                         {"onboard", total}}},
                       {"per_frame",
                        {{"slam", st.slam_ms / frames},
                         {"map_insert", st.map_insert_ms / frames},
                         {"map_layers", st.map_layers_ms / frames},
                         {"roadmap", st.roadmap_ms / frames},
                         {"executive", st.executive_ms / frames},
                         {"onboard", total / frames}}}};
  return doc;
}

void prepareRunDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(dir.string() + " exists and is not a directory");
  const auto probe = dir / ".morphnav-write-test";
  {
    std::ofstream f(probe);
    if (!f) throw std::runtime_error("cannot write into " + dir.string());
  }
  std::filesystem::remove(probe, ec);
}

void writeRunDirectory(const RunResult& r, const std::filesystem::path& dir) {
  prepareRunDirectory(dir);
  std::ofstream s(dir / "summary.json");
  s << summaryJson(r).dump(2) << "\n";
  std::ofstream t(dir / "trajectory.csv");
  t << r.trajectory_csv;
  if (!r.slam_csv.empty()) {
    std::ofstream c(dir / "slam.csv");
    c << r.slam_csv;
    if (!c) throw std::runtime_error("cannot write slam.csv into " + dir.string());
  }
  if (!s || !t) throw std::runtime_error("cannot write into " + dir.string());
  writeReport(dir / "report.html", "morphnav " + r.scenario + " - " + r.policy, {&r});
}

}  // namespace morphnav::stack
