#include "stack/run_report.hpp"

#include "bridge/html_report.hpp"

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
  json timeline = json::array();
  for (const auto& t : r.transitions)
    timeline.push_back({{"t", t.time_s},
                        {"from", std::string(mission::stateName(t.from))},
                        {"to", std::string(mission::stateName(t.to))},
                        {"reason", t.reason}});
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
                 {{"ground", r.predicted_ground_j},
                  {"air", r.predicted_air_j},
                  {"transition", r.predicted_transition_j}}},
                {"measured",
                 {{"ground", r.measured_ground_j},
                  {"air", r.measured_air_j},
                  {"transition", r.measured_transition_j}}}}},
              {"timeline", timeline}};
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
  return bridge::writeHtmlReport(path, title, reportJson(title, runs));
}

}  // namespace morphnav::stack
