#pragma once
// Scenario files (YAML, see docs/scenarios.md): world geometry, optional recorded map data
// (point cloud, OctoMap), the robot profile, the start pose and ordered goal waypoints.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.hpp"
#include "core/geometry.hpp"
#include "robot/robot_profile.hpp"
#include "world/world.hpp"

namespace morphnav::world {

/// Parameters of the map pipeline a scenario may tune (block `mapping:`).
struct MapSettings {
  double resolution = 0.05;        ///< OctoMap voxel edge and costmap cell, m
  double band_min = 0.05;          ///< height band: lowest obstacle height above local ground, m
  double band_margin = 0.10;       ///< band top = UGV height + margin, m
  double inflation_radius = 0.55;  ///< costmap_2d inflation radius, m (Nav2 default)
  double cost_scaling = 3.0;       ///< k in 252 exp(-k (d - r_inscribed)) (Nav2 default)
};

struct Waypoint {
  std::string name;
  core::Vec3 position = core::Vec3::Zero();  ///< z: surface height when the file gives only x, y
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< file path or "<builtin NAME>"
  World world;
  std::string robot_source;  ///< "m4" or the profile path
  robot::RobotProfile robot;
  core::Pose3 start;
  std::vector<Waypoint> goals;
  std::optional<std::filesystem::path> point_cloud;  ///< resolved against the scenario folder
  std::optional<std::filesystem::path> octomap;
  MapSettings mapping;
};

/// Parses a scenario document; relative paths resolve against `base_dir`. Throws ConfigError.
Scenario loadScenario(const core::ConfigNode& root, const std::filesystem::path& base_dir);
Scenario loadScenario(const std::filesystem::path& path);
/// The scenarios compiled into the binary.
std::vector<std::string> builtinScenarioNames();
/// Throws std::invalid_argument for an unknown name.
Scenario loadBuiltinScenario(std::string_view name);
std::string_view builtinScenarioYaml(std::string_view name);
/// A builtin name (e.g. `cast_arena`) or a file path.
Scenario loadScenarioByNameOrPath(const std::string& name_or_path);

}  // namespace morphnav::world
