// `morphnav sim SCENARIO [--policy ground-first|energy-optimal] [--perception truth|slam]
// [--map given|online] [--seed N] [--out DIR] [--json] [--faults SPEC]`: one simulated mission
// through the real MAVLink and MCU drivers.

#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "stack/run_summary.hpp"
#include "stack/sim_runner.hpp"

namespace morphnav::cli {
namespace {

struct SimArgs {
  std::string scenario;
  std::string policy = "ground-first";
  std::uint64_t seed = 1;
  std::string out;
  std::string faults;
  std::string perception = "truth";
  std::string map = "given";
  std::string follower = "trajectory";
  stack::OnlineMapParams online;
  int camera_width = 0, camera_height = 0;
  bool json = false;
};

}  // namespace

int missionExitCode(const std::string& outcome) {
  if (outcome == "success") return kExitOk;
  if (outcome.rfind("failed:", 0) == 0) return kExitFailed;
  return kExitRuntimeFault;  // aborted by a failsafe: link lost, battery, morph, localization
}

void printRunTable(const stack::RunResult& r, std::ostream& os) {
  os << "mission '" << r.scenario << "', policy " << r.policy << ": " << r.outcome << "\n";
  Table t({"#", "goal", "reached", "modes", "ground m", "air m", "measured J", "predicted J"});
  int i = 0;
  for (const auto& g : r.goals) {
    std::string modes;
    for (const auto& m : g.report.modes)
      modes += (modes.empty() ? "" : ">") + m;
    t.row({std::to_string(++i), g.report.name, g.report.reached ? "yes" : "no",
           modes.empty() ? "-" : modes, fmt(g.report.distance_ground_m),
           fmt(g.report.distance_air_m), fmt(g.measured_j, 0), fmt(g.report.predictedTotal(), 0)});
  }
  t.print(os);
  os << "energy J: measured " << fmt(r.measuredTotal(), 0) << " (ground "
     << fmt(r.measured_ground_j, 0) << ", air " << fmt(r.measured_air_j, 0) << ", transition "
     << fmt(r.measured_transition_j, 0) << "), predicted " << fmt(r.predictedTotal(), 0)
     << " (ground " << fmt(r.predicted_ground_j, 0) << ", air " << fmt(r.predicted_air_j, 0)
     << ", transition " << fmt(r.predicted_transition_j, 0) << ")\n";
  os << "collisions " << r.collisions << ", morphs " << r.morphs << ", sim " << fmt(r.sim_time_s, 1)
     << " s, wall " << fmt(r.wall_time_s, 2) << " s\n";
  if (r.slam) {
    os << "slam: " << r.slam_stats.tracked_frames << "/" << r.slam_stats.frames
       << " frames tracked, " << r.slam_stats.tracking_losses << " losses, "
       << r.slam_stats.loop_closures << " loop closures; error vs truth rmse "
       << fmt(r.slam->rmse_m, 3) << " m, max " << fmt(r.slam->max_m, 3) << " m; "
       << fmt(r.slam->mean_ms, 1) << " ms/frame\n";
  }
  if (r.online_map) {
    const auto& m = *r.online_map;
    os << "map online: " << m.stats.frames_inserted << " frames inserted, " << m.stats.layer_updates
       << " layer updates (" << m.stats.reanchors << " re-anchored after loop closures), "
       << m.roadmap_rebuilds << " roadmap rebuilds; " << m.lethal_cells_seen << "/"
       << m.lethal_cells_truth << " true obstacle cells seen, " << m.lethal_cells_false
       << " false\n";
  }
  if (r.stages.camera_frames > 0) {
    const auto& st = r.stages;
    const double n = st.camera_frames;
    os << "onboard CPU ms/frame (" << st.camera_frames << " frames): slam "
       << fmt(st.slam_ms / n, 1) << ", map insert " << fmt(st.map_insert_ms / n, 1)
       << ", map layers " << fmt(st.map_layers_ms / n, 1) << ", roadmap "
       << fmt(st.roadmap_ms / n, 1) << ", executive " << fmt(st.executive_ms / n, 1) << "\n";
  }
}

void registerSimCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimArgs>();
  auto* cmd = app.add_subcommand("sim", "run one simulated mission (real MAVLink + MCU drivers)");
  cmd->add_option("scenario", args->scenario, "builtin name or scenario file")->required();
  cmd->add_option("--policy", args->policy, "ground-first | energy-optimal")->capture_default_str();
  cmd->add_option("--seed", args->seed, "simulation seed")
      ->capture_default_str()
      ->check(decimalUnsigned());
  cmd->add_option("--out", args->out,
                  "run directory (summary.json, trajectory.csv, slam.csv, log.mcap, report.html)");
  cmd->add_option("--faults", args->faults,
                  "e.g. fc_mute@air+5,mcu_cut@20,loc_drop@10,battery=0.19,jam_joint=0");
  cmd->add_option("--perception", args->perception,
                  "truth (ground-truth pose) | slam (SLAM on the simulated camera + IMU)")
      ->capture_default_str();
  cmd->add_option("--map", args->map,
                  "given (the scenario's geometry) | online (built from the camera, from empty)")
      ->capture_default_str();
  cmd->add_option("--flight-follower", args->follower,
                  "trajectory (jerk-limited, feed-forward, delay-compensated) | carrot (position "
                  "only, the former follower)")
      ->capture_default_str();
  cmd->add_option("--map-stride", args->online.stride, "online: pixels between depth rays")
      ->capture_default_str();
  cmd->add_option("--map-every", args->online.insert_every, "online: insert every n-th frame")
      ->capture_default_str();
  cmd->add_option("--map-range", args->online.max_range_m, "online: ray length cut, m")
      ->capture_default_str();
  cmd->add_option("--camera-width", args->camera_width, "image width (profile's)");
  cmd->add_option("--camera-height", args->camera_height, "image height (profile's)");
  cmd->add_flag("--json", args->json, "print summary.json on stdout");
  cmd->callback([args, &exit_code] {
    exit_code = runGuarded([&] {
      const auto policy = mission::parsePolicy(args->policy);
      if (!policy) throw InputError("--policy: expected ground-first or energy-optimal");
      stack::RunOptions opt;
      opt.policy = *policy;
      opt.seed = args->seed;
      if (args->perception == "slam") {
        opt.perception = stack::Perception::kSlam;
      } else if (args->perception != "truth") {
        throw InputError("--perception: expected truth or slam, got '" + args->perception + "'");
      }
      if (args->map == "online") {
        opt.map = stack::MapSource::kOnline;
      } else if (args->map != "given") {
        throw InputError("--map: expected given or online, got '" + args->map + "'");
      }
      if (args->online.stride < 1 || args->online.insert_every < 1 ||
          !(args->online.max_range_m > 0.0) || !std::isfinite(args->online.max_range_m)) {
        throw InputError("--map-stride and --map-every must be >= 1, --map-range > 0");
      }
      const auto follower = mission::parseFlightFollower(args->follower);
      if (!follower)
        throw InputError("--flight-follower: expected trajectory or carrot, got '" +
                         args->follower + "'");
      opt.executive.flight_follower = *follower;
      opt.online = args->online;
      opt.camera_width = args->camera_width;
      opt.camera_height = args->camera_height;
      try {
        opt.faults = stack::parseFaultSpec(args->faults);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--faults: ") + e.what());
      }
      // The scenario's recorded map data (point cloud, .bt) is input too: exit 2, as in `map`.
      auto world = [&] {
        try {
          return stack::MissionWorld(loadScenarioArg(args->scenario));
        } catch (const mapping::MapInputError& e) {
          throw InputError(e.what());
        }
      }();
      if (!args->out.empty()) {
        // Checked before the mission: the log is written while it runs.
        try {
          stack::prepareRunDirectory(args->out);
        } catch (const std::runtime_error& e) {
          throw InputError(std::string("--out: ") + e.what());
        }
        opt.log_path = std::filesystem::path(args->out) / "log.mcap";
      }
      const stack::RunResult r = stack::runSimMission(world, opt);
      if (!args->out.empty()) stack::writeRunDirectory(r, args->out);
      if (args->json) {
        printJson(stack::summaryJson(r));
      } else {
        printRunTable(r, std::cout);
      }
      return missionExitCode(r.outcome);
    });
  });
}

}  // namespace morphnav::cli
