#include "stack/run_report.hpp"

#include "bridge/html_report.hpp"
#include "core/logging.hpp"
#include "stack/run_summary.hpp"

namespace morphnav::stack {

using nlohmann::json;

json reportRunJson(const RunResult& r) {
  json goals = json::array();
  for (const auto& g : r.goals) {
    const auto& p = g.report.position;
    goals.push_back({{"name", g.report.name},
                     {"position", {p.x(), p.y(), p.z()}},
                     {"reached", g.report.reached}});
  }
  json run = {{"policy", r.policy},
              {"scenario", r.scenario},
              {"outcome", r.outcome},
              {"perception", r.slam ? "slam" : "truth"},
              {"map", r.online_map ? "online" : "given"},
              {"sim_time_s", r.sim_time_s},
              {"collisions", r.collisions},
              {"goals", goals},
              {"energy",
               {{"predicted",
                 modeEnergyJson(r.predicted_ground_j, r.predicted_air_j, r.predicted_transition_j)},
                {"measured",
                 modeEnergyJson(r.measured_ground_j, r.measured_air_j, r.measured_transition_j)}}},
              {"timeline", transitionsJson(r.transitions)}};
  // What the recorder kept (world, trajectory, estimate, plans, roadmap, occupancy, tolerance).
  for (const char* k :
       {"world", "tolerance", "trajectory", "estimate", "plans", "roadmap", "occupancy"})
    run[k] = r.report.is_object() && r.report.contains(k) ? r.report[k] : json(nullptr);
  return run;
}

json reportJson(const std::string& title, const std::vector<const RunResult*>& runs) {
  json list = json::array();
  for (const RunResult* r : runs)
    list.push_back(reportRunJson(*r));
  return {{"format", 1}, {"title", title}, {"generated_by", "morphnav"}, {"runs", list}};
}

bool writeReport(const std::filesystem::path& path, const std::string& title,
                 const std::vector<const RunResult*>& runs) {
  if (!bridge::htmlReportAvailable()) {
    // Said, not silent: the run directory is complete except for its report.
    core::logger()->warn("no {}: {}", path.string(), bridge::htmlReportUnavailableReason());
    return false;
  }
  return bridge::writeHtmlReport(path, title, reportJson(title, runs));
}

}  // namespace morphnav::stack
