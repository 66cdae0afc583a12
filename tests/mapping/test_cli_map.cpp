// `morphnav map` as a user runs it: files written, JSON statistics, exit codes.

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"

namespace {

using morphnav::testutil::runCommand;
const std::string kExe = MORPHNAV_EXE;
const std::filesystem::path kSource = MORPHNAV_SOURCE_DIR;

std::filesystem::path tempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("morphnav_cli_map_" + name);
  std::filesystem::remove_all(d);
  return d;
}

TEST(CliMap, BuiltinCastArenaWritesMapFiles) {
  const auto out = tempDir("cast");
  const auto r = runCommand(kExe + " map cast_arena --out " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["scenario"], "cast_arena");
  EXPECT_EQ(doc["costmap"]["size"], nlohmann::json::array({200, 200}));
  EXPECT_EQ(doc["costmap"]["unknown"], 0);
  EXPECT_GT(doc["costmap"]["lethal"].get<int>(), 0);
  EXPECT_EQ(doc["surfaces"].size(), 2u);  // outside the enclosure, inside it
  for (const char* f : {"map.bt", "costmap.pgm", "costmap_raw.pgm", "costmap.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  // P5 header + 200 x 200 bytes.
  EXPECT_EQ(std::filesystem::file_size(out / "costmap.pgm"),
            std::string("P5\n# morphnav costmap\n200 200\n255\n").size() + 40000u);
  std::filesystem::remove_all(out);
}

TEST(CliMap, RecordedCloudIsAddedToTheMap) {
  const auto out = tempDir("cloud");
  const auto r =
      runCommand(kExe + " map " + (kSource / "tests/data/map_scenarios/with_cloud.yaml").string() +
                 " --out " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["voxels"]["cloud_points"], 3);
  EXPECT_EQ(doc["voxels"]["occupied"], 200 * 200 + 3);  // ground layer + three points
  std::filesystem::remove_all(out);
}

TEST(CliMap, BadInputExitsWithTwo) {
  const auto out = tempDir("bad");
  for (const std::string& arg :
       {(kSource / "tests/data/map_scenarios/bad_cloud.yaml").string(),
        (kSource / "tests/data/bad_scenarios/unknown_key.yaml").string(), std::string("nope")}) {
    const auto r = runCommand(kExe + " map " + arg + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << arg << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  }
  const auto r = runCommand(kExe + " map cast_arena");  // --out missing
  EXPECT_EQ(r.exit_code, 2);
  std::filesystem::remove_all(out);
}

}  // namespace
