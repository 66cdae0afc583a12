// `morphnav slam-export SCENARIO --out DIR`: a simulated RGB-D + IMU sequence with ground truth
// in TUM format (slam_export.cpp does the work).

#include "cli_common.hpp"
#include "commands.hpp"
#include "slam_export.hpp"

namespace morphnav::cli {

void registerSlamExportCommand(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SlamExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "slam-export", "render a simulated RGB-D + IMU sequence with ground truth (TUM format)");
  cmd->add_option("scenario", opt->scenario, "built-in scenario name or scenario file")->required();
  cmd->add_option("--out", opt->out, "output directory (new or empty)")->required();
  cmd->add_option("--frames", opt->frames, "stop after N frames (default: the whole route)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rate", opt->rate_hz, "camera rate, Hz (default: the profile's, 15)");
  cmd->add_option("--width", opt->width, "image width (default: the profile's, 640)");
  cmd->add_option("--height", opt->height, "image height (default: the profile's, 480)");
  cmd->add_option("--seed", opt->seed, "simulation seed")
      ->capture_default_str()
      ->check(decimalUnsigned());
  cmd->add_option("--blank-frames", opt->blank,
                  "A:B: frames A..B-1 get a uniform grey image (depth kept), a textureless view");
  cmd->add_flag("--json", opt->json, "one JSON document on stdout");
  cmd->callback([opt, &exit_code] { exit_code = runGuarded([&] { return runSlamExport(*opt); }); });
}

}  // namespace morphnav::cli
