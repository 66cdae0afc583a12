#include "stack/run_summary.hpp"

#include <fstream>
#include <stdexcept>

namespace morphnav::stack {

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
  nlohmann::json trans = nlohmann::json::array();
  for (const auto& t : r.transitions)
    trans.push_back({{"t", t.time_s},
                     {"from", std::string(stateName(t.from))},
                     {"to", std::string(stateName(t.to))},
                     {"reason", t.reason}});
  const double pred = r.predictedTotal(), meas = r.measuredTotal();
  nlohmann::json doc = {{"scenario", r.scenario},
                        {"policy", r.policy},
                        {"goals", goals},
                        {"energy_j",
                         {{"predicted", pred},
                          {"measured", meas},
                          {"error_pct", meas > 0 ? 100.0 * (pred - meas) / meas : 0.0},
                          {"by_mode",
                           {{"ground", r.measured_ground_j},
                            {"air", r.measured_air_j},
                            {"transition", r.measured_transition_j}}},
                          {"predicted_by_mode",
                           {{"ground", r.predicted_ground_j},
                            {"air", r.predicted_air_j},
                            {"transition", r.predicted_transition_j}}}}},
                        {"collisions", r.collisions},
                        {"morphs", r.morphs},
                        {"transitions", trans},
                        {"sim_failures", r.sim_failures},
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
                   {"loop_closures", st.loop_closures},
                   {"keyframes", st.keyframes},
                   {"error_rmse_m", r.slam->rmse_m},
                   {"error_max_m", r.slam->max_m},
                   {"ms_per_frame", r.slam->mean_ms}};
  }
  return doc;
}

void writeRunDirectory(const RunResult& r, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  std::ofstream s(dir / "summary.json");
  s << summaryJson(r).dump(2) << "\n";
  std::ofstream t(dir / "trajectory.csv");
  t << r.trajectory_csv;
  if (!s || !t) throw std::runtime_error("cannot write into " + dir.string());
}

}  // namespace morphnav::stack
