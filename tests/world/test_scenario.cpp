// Scenario loading: shipped scenarios, the builtin set, and bad files with key path + line.

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <numbers>

#include "core/config.hpp"
#include "world/scenario.hpp"

namespace morphnav::world {
namespace {

const std::filesystem::path kSource = MORPHNAV_SOURCE_DIR;

TEST(Scenario, EveryShippedFileLoadsAndMatchesItsBuiltinCopy) {
  for (const auto& name : builtinScenarioNames()) {
    SCOPED_TRACE(name);
    const Scenario file = loadScenario(kSource / "scenarios" / (name + ".yaml"));
    const Scenario builtin = loadBuiltinScenario(name);
    EXPECT_EQ(file.name, name);
    EXPECT_EQ(builtin.name, name);
    EXPECT_EQ(file.world.solids().size(), builtin.world.solids().size());
    EXPECT_FALSE(file.goals.empty());
    EXPECT_EQ(builtin.source, "<builtin " + name + ">");
  }
}

TEST(Scenario, CastArenaHasAClosedEnclosureAndThreeWaypoints) {
  const Scenario sc = loadBuiltinScenario("cast_arena");
  ASSERT_EQ(sc.goals.size(), 3u);
  EXPECT_NEAR(sc.world.bounds().size().x(), 10.0, 1e-12);
  EXPECT_NEAR(sc.world.bounds().size().z(), 4.0, 1e-12);
  // A UGV-sized box cannot leave the enclosure along any horizontal line from wp2: sweep
  // rays at the UGV's mid-height in 360 directions; each must hit a 1 m wall within 4 m.
  const core::Vec3 wp2 = sc.goals[1].position + core::Vec3(0, 0, 0.2);
  for (int i = 0; i < 360; ++i) {
    const double a = i * std::numbers::pi / 180.0;
    const auto hit = sc.world.raycast(wp2, {std::cos(a), std::sin(a), 0.0}, 4.0);
    ASSERT_TRUE(hit) << "direction " << i;
    EXPECT_NEAR(sc.world.solids()[hit->object_id].zMax(), 1.0, 1e-12);
  }
  // wp1 is outside (ray to wp2 crosses a wall), wp3 shares the enclosure with wp2.
  const auto line_of = [&](const core::Vec3& a, const core::Vec3& b) {
    const core::Vec3 lift(0, 0, 0.2);
    return sc.world.raycast(a + lift, (b - a).normalized(), (b - a).norm());
  };
  EXPECT_TRUE(line_of(sc.goals[0].position, sc.goals[1].position));
  EXPECT_FALSE(line_of(sc.goals[1].position, sc.goals[2].position));
}

TEST(Scenario, PlatformGoalTakesThePlatformHeight) {
  const Scenario sc = loadBuiltinScenario("platform");
  EXPECT_DOUBLE_EQ(sc.goals[1].position.z(), 1.2);
  EXPECT_DOUBLE_EQ(sc.goals[0].position.z(), 0.0);
  ASSERT_EQ(sc.world.platformIds().size(), 1u);
}

struct BadCase {
  const char* file;
  const char* key;
  int line;
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, NamesFileKeyAndLine) {
  const BadCase& c = GetParam();
  const auto path = kSource / "tests/data/bad_scenarios" / c.file;
  try {
    loadScenario(path);
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.file(), path.string()) << e.what();
    EXPECT_EQ(e.keyPath(), c.key) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_FALSE(e.problem().empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadScenario,
    ::testing::Values(BadCase{"unknown_key.yaml", "world.obstacles[0].colour", 6},
                      BadCase{"wrong_type.yaml", "world.obstacles[1].radius_m", 9},
                      BadCase{"nan.yaml", "world.ground_height_m", 5},
                      BadCase{"negative_size.yaml", "world.platforms[0].size_m[1]", 6},
                      BadCase{"goal_in_obstacle.yaml", "goals[1].position_m", 10},
                      BadCase{"obstacle_outside.yaml", "world.obstacles[0]", 6},
                      BadCase{"bad_position.yaml", "start.position_m", 5},
                      BadCase{"no_goals.yaml", "goals", 6},
                      BadCase{"unknown_type.yaml", "world.obstacles[0].type", 6},
                      BadCase{"inverted_bounds.yaml", "world.bounds_m", 4},
                      BadCase{"zero_resolution.yaml", "mapping.resolution_m", 9},
                      BadCase{"malformed_yaml.yaml", "", 6},
                      BadCase{"goal_above_max_altitude.yaml", "goals[1].position_m", 9},
                      BadCase{"beyond_octomap_range.yaml", "world.bounds_m", 5}));

TEST(Scenario, NonRegularFilesAreRefusedByType) {
  // A directory would read as an empty document, a FIFO would block: both refused by type.
  const auto dir =
      std::filesystem::temp_directory_path() / ("morphnav_dir_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  try {
    loadScenario(dir);
    FAIL() << "no error for a directory";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  const auto fifo = dir / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    loadScenario(fifo);  // must not block
    FAIL() << "no error for a FIFO";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  // A folder named like a builtin does not hide the builtin.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::create_directories(dir / "cast_arena");
  std::filesystem::current_path(dir);
  EXPECT_EQ(loadScenarioByNameOrPath("cast_arena").name, "cast_arena");
  std::filesystem::current_path(cwd);
  std::filesystem::remove_all(dir);
}

TEST(Scenario, MissingFileIsAConfigError) {
  EXPECT_THROW(loadScenario(kSource / "tests/data/bad_scenarios/does_not_exist.yaml"),
               core::ConfigError);
  EXPECT_THROW(loadBuiltinScenario("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace morphnav::world
