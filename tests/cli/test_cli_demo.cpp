// `morphnav demo`: the main job. The full stack (its default) takes about a minute, so it is
// covered by SlamMission.FullStackFromAnEmptyMap...; here the omniscient variant end to end.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"

using morphnav::testutil::runCommand;

namespace {
const std::string kExe = MORPHNAV_EXE;
}  // namespace

TEST(CliDemo, OmniscientRunsBothPoliciesOnTheGivenMapAndGroundTruth) {
  const auto r = runCommand(kExe + " demo --omniscient --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["runs"].size(), 2u);
  EXPECT_EQ(doc["runs"][0]["policy"], "ground-first");
  EXPECT_EQ(doc["runs"][1]["policy"], "energy-optimal");
  for (const auto& run : doc["runs"]) {
    EXPECT_EQ(run["outcome"], "success");
    EXPECT_EQ(run["perception"], "truth");
    EXPECT_EQ(run["map"], "given");
    EXPECT_EQ(run["collisions"], 0);
    EXPECT_FALSE(run.contains("slam"));  // no SLAM in the omniscient runs
  }
  // The paper's result: energy-optimal spends less than ground-first on cast_arena.
  EXPECT_LT(doc["runs"][1]["energy_j"]["measured"].get<double>(),
            doc["runs"][0]["energy_j"]["measured"].get<double>());
}
