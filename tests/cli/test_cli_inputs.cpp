// Bad input at the command line gives exit 2 with a message naming what was wrong, before any
// work: unknown subcommands, seeds that YAML would not read, an --out that cannot be written,
// a fault spec with a fractional joint, a scenario's unreadable recorded map in `sim`.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "../support/run_process.hpp"

using morphnav::testutil::runCommand;

namespace {
const std::string kExe = MORPHNAV_EXE;
const std::filesystem::path kSource = MORPHNAV_SOURCE_DIR;

void expectBadInput(const std::string& args, const std::string& message) {
  const auto r = runCommand(kExe + " " + args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
}
}  // namespace

TEST(CliInputs, AnUnknownSubcommandIsNamed) {
  expectBadInput("frobnicate", "unknown subcommand 'frobnicate'");
  expectBadInput("--log-level info frobnicate", "unknown subcommand 'frobnicate'");
}

TEST(CliInputs, SeedsAreDecimalAsInYaml) {
  expectBadInput("sim cast_arena --seed -1", "expected a decimal number");
  expectBadInput("sim cast_arena --seed 0x10", "expected a decimal number");
  expectBadInput("plan cast_arena --seed 1e3", "expected a decimal number");
  expectBadInput("sim cast_arena --seed 18446744073709551616", "expected a decimal number");
}

TEST(CliInputs, AnOutThatCannotBeWrittenIsRefusedBeforeTheMission) {
  const auto file =
      std::filesystem::temp_directory_path() / ("morphnav_out_file_" + std::to_string(::getpid()));
  std::ofstream(file) << "x";
  const auto t0 = std::chrono::steady_clock::now();
  // The full stack would run for a minute: a refusal within seconds is one before the run.
  expectBadInput("sim cast_arena --perception slam --map online --out " + file.string(), "--out: ");
  expectBadInput("demo --out " + (file / "sub").string(), "--out: ");
  expectBadInput("sim cast_arena --out /proc/morphnav-not-writable", "--out: ");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  std::filesystem::remove(file);
}

TEST(CliInputs, AFaultSpecJointMustBeAnInteger) {
  expectBadInput("sim cast_arena --faults jam_joint=1.5", "jam_joint=1.5");
}

TEST(CliInputs, SimReadsTheScenariosRecordedMapAsInputLikeMap) {
  expectBadInput("sim " + (kSource / "tests/data/map_scenarios/bad_cloud.yaml").string(),
                 "bad_truncated_binary.ply");
}

TEST(CliInputs, AGoalAboveTheMaximumAltitudeIsRefused) {
  expectBadInput(
      "plan " + (kSource / "tests/data/bad_scenarios/goal_above_max_altitude.yaml").string(),
      "maximum altitude");
}

TEST(CliInputs, ARoadmapOverTheMemoryBudgetIsRefusedBeforeItIsBuilt) {
  // 100 000 nodes per mode on cast_arena asked for about 58 GB of edges (it ended in
  // std::terminate from a worker's bad_alloc, or the kernel's OOM killer).
  const auto t0 = std::chrono::steady_clock::now();
  expectBadInput("plan cast_arena --ground-nodes 100000 --air-nodes 100000", "over the budget");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
}

TEST(CliInputs, RoadmapOutIsCheckedBeforeTheBuild) {
  expectBadInput("plan cast_arena --roadmap-out " + std::filesystem::temp_directory_path().string(),
                 "is a directory");
  expectBadInput("plan cast_arena --roadmap-out /proc/morphnav-nope/r.bin", "cannot write");
}
