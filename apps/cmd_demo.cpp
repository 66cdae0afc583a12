// `morphnav demo [--out DIR] [--json]`: the paper's experiment on the built-in cast_arena with
// both policies, and a comparison table.

#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "core/clock.hpp"
#include "stack/run_summary.hpp"
#include "stack/sim_runner.hpp"

namespace morphnav::cli {

int missionExitCode(const std::string& outcome);
void printRunTable(const stack::RunResult& r, std::ostream& os);

void registerDemoCommand(CLI::App& app, int& exit_code) {
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("demo", "the paper's experiment (cast_arena), both policies");
  cmd->add_option("--out", *out, "directory for one run directory per policy");
  cmd->add_flag("--json", *json, "print {runs: [...]} on stdout");
  cmd->callback([out, json, &exit_code] {
    exit_code = runGuarded([&] {
      core::RealClock wall;
      stack::MissionWorld world(world::loadBuiltinScenario("cast_arena"));
      std::vector<stack::RunResult> runs;
      for (auto p : {mission::Policy::kGroundFirst, mission::Policy::kEnergyOptimal}) {
        stack::RunOptions opt;
        opt.policy = p;
        runs.push_back(stack::runSimMission(world, opt));
        if (!out->empty())
          stack::writeRunDirectory(runs.back(), std::string(*out) + "/" + runs.back().policy);
      }
      const double total_wall = wall.now();
      int code = kExitOk;
      for (const auto& r : runs)
        code = std::max(code, missionExitCode(r.outcome));
      if (*json) {
        nlohmann::json doc = {{"runs", nlohmann::json::array()}, {"wall_time_s", total_wall}};
        for (const auto& r : runs)
          doc["runs"].push_back(stack::summaryJson(r));
        printJson(doc);
        return code;
      }
      for (const auto& r : runs) {
        printRunTable(r, std::cout);
        std::cout << "\n";
      }
      Table t({"policy", "outcome", "goals", "measured J", "predicted J", "error %", "sim s",
               "wall s"});
      for (const auto& r : runs) {
        int reached = 0;
        for (const auto& g : r.goals)
          reached += g.report.reached;
        const double m = r.measuredTotal(), pr = r.predictedTotal();
        t.row({r.policy, r.outcome, std::to_string(reached) + "/" + std::to_string(r.goals.size()),
               fmt(m, 0), fmt(pr, 0), fmt(m > 0 ? 100.0 * (pr - m) / m : 0.0, 1),
               fmt(r.sim_time_s, 1), fmt(r.wall_time_s, 2)});
      }
      t.print(std::cout);
      if (runs.size() == 2 && runs[0].measuredTotal() > 0)
        std::cout << "energy-optimal uses "
                  << fmt(100.0 * (1.0 - runs[1].measuredTotal() / runs[0].measuredTotal()), 1)
                  << " % less energy than ground-first (simulated battery); total wall time "
                  << fmt(total_wall, 2) << " s\n";
      return code;
    });
  });
}

}  // namespace morphnav::cli
