// `morphnav plan --lazy` as a user runs it: the plan of the eager roadmap, with most of the
// roadmap's edges left unchecked.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"

using morphnav::testutil::runCommand;

namespace {
const std::string kExe = MORPHNAV_EXE;
}

TEST(CliPlanLazy, SamePlanAsTheEagerRoadmap) {
  // cast_arena waypoint 1 -> 2: over the enclosure wall.
  const std::string query = " plan cast_arena --from -2.5,2,0 --to 1.5,1,0 --json";
  const auto eager = runCommand(kExe + query);
  const auto lazy = runCommand(kExe + query + " --lazy");
  ASSERT_EQ(eager.exit_code, 0) << eager.err;
  ASSERT_EQ(lazy.exit_code, 0) << lazy.err;
  const auto e = nlohmann::json::parse(eager.out), l = nlohmann::json::parse(lazy.out);
  EXPECT_FALSE(e["roadmap"]["lazy"].get<bool>());
  EXPECT_TRUE(l["roadmap"]["lazy"].get<bool>());
  EXPECT_EQ(e["roadmap"]["edges_unchecked"].get<long>(), 0);
  const long stored =
      l["roadmap"]["ground_edges"].get<long>() + l["roadmap"]["air_edges"].get<long>();
  EXPECT_GT(l["roadmap"]["edges_unchecked"].get<long>(), stored * 9 / 10);
  EXPECT_EQ(l["transitions"], e["transitions"]);
  const double want = e["energy_j"]["total"].get<double>();
  EXPECT_GT(e["transitions"].get<int>(), 0);  // the query does fly
  EXPECT_NEAR(l["energy_j"]["total"].get<double>(), want, 1e-9 * want);
}
