// `morphnav demo [--omniscient] [--out DIR] [--json]`: the paper's experiment on the built-in
// cast_arena with both policies, and a comparison table. By default the robot perceives (SLAM
// on the simulated D455 + IMU, map built online from an empty one) and each run is compared with
// the omniscient run of the same policy (given map, ground-truth pose); --omniscient: only those.

#include <exception>
#include <iostream>
#include <thread>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "core/clock.hpp"
#include "stack/run_report.hpp"
#include "stack/run_summary.hpp"
#include "stack/sim_runner.hpp"

namespace morphnav::cli {

int missionExitCode(const std::string& outcome);
void printRunTable(const stack::RunResult& r, std::ostream& os);

void registerDemoCommand(CLI::App& app, int& exit_code) {
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto full = std::make_shared<bool>(true);
  auto* cmd = app.add_subcommand("demo", "the paper's experiment (cast_arena), both policies");
  cmd->add_option("--out", *out, "directory for one run directory per policy");
  cmd->add_flag("--json", *json, "print {runs: [...]} on stdout");
  cmd->add_flag("--full-stack", *full,
                "SLAM pose and a map built online from the camera, vs the omniscient runs "
                "(the default)");
  cmd->add_flag_callback(
      "--omniscient", [full] { *full = false; },
      "only the omniscient runs: the scenario's map and the ground-truth pose (about 1 s)");
  cmd->callback([out, json, full, &exit_code] {
    exit_code = runGuarded([&] {
      core::RealClock wall;
      stack::MissionWorld world(world::loadBuiltinScenario("cast_arena"));
      const std::vector<mission::Policy> policies = {mission::Policy::kGroundFirst,
                                                     mission::Policy::kEnergyOptimal};
      std::vector<stack::RunResult> runs(policies.size()), omniscient;
      std::vector<stack::RunOptions> opts(policies.size());
      if (!out->empty()) {
        // Checked before the missions: each run's log is written while it runs.
        for (const auto p : policies) {
          const auto dir = std::filesystem::path(*out) / std::string(mission::policyName(p));
          try {
            stack::prepareRunDirectory(dir);
          } catch (const std::runtime_error& e) {
            throw InputError(std::string("--out: ") + e.what());
          }
        }
      }
      for (std::size_t i = 0; i < policies.size(); ++i) {
        opts[i].policy = policies[i];
        if (*full) {
          // The omniscient runs first (they also build the shared given-map roadmap).
          omniscient.push_back(stack::runSimMission(world, opts[i]));
          opts[i].perception = stack::Perception::kSlam;
          opts[i].map = stack::MapSource::kOnline;
        }
        // The log of the run that fills the run directory (the full-stack one by default).
        if (!out->empty())
          opts[i].log_path = std::filesystem::path(*out) /
                             std::string(mission::policyName(policies[i])) / "log.mcap";
      }
      if (*full) {
        // The full-stack missions are independent (own simulator, links, SLAM, live map and
        // roadmap; the shared world is only read): one thread each.
        std::vector<std::exception_ptr> errors(policies.size());
        std::vector<std::thread> threads;
        for (std::size_t i = 0; i < policies.size(); ++i) {
          threads.emplace_back([&, i] {
            try {
              runs[i] = stack::runSimMission(world, opts[i]);
            } catch (...) {
              errors[i] = std::current_exception();
            }
          });
        }
        for (auto& t : threads)
          t.join();
        for (const auto& e : errors)
          if (e) std::rethrow_exception(e);
      } else {
        for (std::size_t i = 0; i < policies.size(); ++i)
          runs[i] = stack::runSimMission(world, opts[i]);
      }
      if (!out->empty()) {
        for (const auto& r : runs)
          stack::writeRunDirectory(r, std::string(*out) + "/" + r.policy);
        std::vector<const stack::RunResult*> both;
        for (const auto& r : runs)
          both.push_back(&r);
        stack::writeReport(std::filesystem::path(*out) / "report.html",
                           "morphnav demo - cast_arena", both);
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
      if (!omniscient.empty()) {
        Table c({"policy", "full stack", "omniscient", "energy full / omniscient J", "diff %",
                 "SLAM rmse / max m", "collisions"});
        for (std::size_t i = 0; i < runs.size(); ++i) {
          const auto& r = runs[i];
          const auto& o = omniscient[i];
          const double m = r.measuredTotal(), mo = o.measuredTotal();
          c.row({r.policy, r.outcome, o.outcome, fmt(m, 0) + " / " + fmt(mo, 0),
                 fmt(mo > 0 ? 100.0 * (m - mo) / mo : 0.0, 1),
                 r.slam ? fmt(r.slam->rmse_m, 3) + " / " + fmt(r.slam->max_m, 3) : "-",
                 std::to_string(r.collisions)});
        }
        std::cout << "\nthe robot perceiving (SLAM + online map) against the omniscient run:\n";
        c.print(std::cout);
      }
      if (!out->empty())
        std::cout << "run directories and report.html in " << *out << " (morphnav view " << *out
                  << " serves the report; log.mcap per policy opens in Foxglove)\n";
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
