// `morphnav plan-ground` as a user runs it: JSON fields of DESIGN.md and exit codes.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"

using morphnav::testutil::runCommand;

namespace {
const std::string kExe = MORPHNAV_EXE;
}

TEST(CliPlanGround, FeasibleOutsidePathHasDocumentedFields) {
  const auto r = runCommand(kExe + " plan-ground cast_arena --from -3.5,-3.5 --to -2.5,2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["feasible"].get<bool>());
  for (const char* k : {"length_m", "cost", "plan_time_ms", "path"})
    EXPECT_TRUE(doc.contains(k)) << k;
  const auto& path = doc["path"];
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(path.front()[0].get<double>(), -3.5, 0.05);
  EXPECT_NEAR(path.back()[1].get<double>(), 2.0, 0.05);
  // The path is at least the straight-line distance long.
  EXPECT_GE(doc["length_m"].get<double>(), std::hypot(1.0, 5.5) - 0.1);
}

TEST(CliPlanGround, EnclosureIsNoPathWithExitOne) {
  const auto r = runCommand(kExe + " plan-ground cast_arena --from -2.5,2 --to 1.5,1 --json");
  EXPECT_EQ(r.exit_code, 1);
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_FALSE(doc["feasible"].get<bool>());
  EXPECT_EQ(doc["reason"], "no_path");
}

TEST(CliPlanGround, ImpossibleGoalsAndBadInput) {
  auto r = runCommand(kExe + " plan-ground cast_arena --to 40,0 --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["reason"], "goal_off_map");
  r = runCommand(kExe + " plan-ground cast_arena --to 0.45,0 --json");  // on the enclosure wall
  EXPECT_EQ(nlohmann::json::parse(r.out)["reason"], "goal_in_collision");
  r = runCommand(kExe + " plan-ground cast_arena --from 1,nan");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--from"), std::string::npos) << r.err;
  r = runCommand(kExe + " plan-ground cast_arena --to 1,2,3");
  EXPECT_EQ(r.exit_code, 2);
  r = runCommand(kExe + " plan-ground no_such_scenario");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_scenario"), std::string::npos) << r.err;
}

// `morphnav plan`'s comparison line for the paper's policy checks the whole straight flight:
// with the goal inside a box roofed at 1.0 .. 1.1 m the level leg at the fixed 1.8 m is clear
// (the UAS sphere passes over the roof), but the descent is not (it said "clear" before).
TEST(CliPlan, PaperPolicyComparisonChecksTheDescentUnderARoof) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("morphnav_roof_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "roofed_box.yaml";
  std::ofstream(file) << R"(scenario: {name: roofed_box, robot: m4}
world:
  bounds_m: {min: [-2.0, -3.0, 0.0], max: [7.0, 3.0, 4.0]}
  ground_height_m: 0.0
  obstacles:
    - {name: west, center_m: [3.0, 0.0], size_m: [0.1, 2.0, 1.0]}
    - {name: east, center_m: [5.0, 0.0], size_m: [0.1, 2.0, 1.0]}
    - {name: south, center_m: [4.0, -1.0], size_m: [2.1, 0.1, 1.0]}
    - {name: north, center_m: [4.0, 1.0], size_m: [2.1, 0.1, 1.0]}
    - {name: roof, center_m: [4.0, 0.0], size_m: [2.2, 2.2, 0.1], base_m: 1.0}
start: {position_m: [0.0, 0.0], yaw_rad: 0.0}
goals:
  - {name: inside, position_m: [4.0, 0.0]}
)";
  const auto r = runCommand(kExe + " plan " + file.string() + " --json");
  std::filesystem::remove_all(dir);
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_TRUE(doc.contains("compare") && doc["compare"].contains("paper_policy")) << r.out;
  const auto& paper = doc["compare"]["paper_policy"];
  EXPECT_EQ(paper["mode"], "air");
  EXPECT_FALSE(paper["feasible"].get<bool>());
  EXPECT_NE(paper["note"].get<std::string>().find("descent"), std::string::npos) << paper;
}
