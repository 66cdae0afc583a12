#include "world/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace morphnav::embedded {
std::string_view cast_arena_yaml();
std::string_view open_field_yaml();
std::string_view platform_yaml();
std::string_view gap_detour_yaml();
std::string_view warehouse_yaml();
}  // namespace morphnav::embedded

namespace morphnav::world {
namespace {

using core::ConfigNode;
using core::Range;

core::Vec3 vec3(const std::vector<double>& v) {
  return {v[0], v[1], v[2]};
}

// A box-shaped entry: center_m [x, y], size_m [l, w, h], base_m (default ground), yaw_rad.
Solid readBox(const ConfigNode& n, double ground, bool platform) {
  const auto c = n.numbers("center_m", 2);
  const auto s = n.numbers("size_m", 3, Range::positive());
  const double base = n.number("base_m", ground, Range::any());
  const double yaw =
      n.number("yaw_rad", 0.0, Range::between(-2 * std::numbers::pi, 2 * std::numbers::pi));
  Solid solid = Solid::box({c[0], c[1], base + 0.5 * s[2]}, vec3(s), yaw, platform);
  solid.name = n.string("name", "");
  return solid;
}

Solid readObstacle(const ConfigNode& n, double ground) {
  const std::string type = n.choice("type", {"box", "cylinder"}, "box");
  if (type == "box") return readBox(n, ground, false);
  const auto c = n.numbers("center_m", 2);
  const double r = n.number("radius_m", Range::positive());
  const double h = n.number("height_m", Range::positive());
  const double base = n.number("base_m", ground, Range::any());
  Solid solid = Solid::cylinder({c[0], c[1]}, r, base, base + h);
  solid.name = n.string("name", "");
  return solid;
}

void requireInside(const ConfigNode& n, const std::string& key, const core::Aabb& b,
                   const core::Aabb& box) {
  constexpr double kTol = 1e-9;
  if ((box.min.array() < b.min.array() - kTol).any() ||
      (box.max.array() > b.max.array() + kTol).any()) {
    n.fail(key, "lies (partly) outside world.bounds_m");
  }
}

// position_m [x, y] (z = drivable surface there) or [x, y, z]; must be inside the bounds and
// not inside a solid.
core::Vec3 readPosition(const ConfigNode& n, const World& w) {
  const auto v = n.numbers("position_m", 0);
  if (v.size() != 2 && v.size() != 3) {
    n.fail("position_m", "expected a sequence of 2 or 3 numbers [x, y(, z)]");
  }
  core::Vec3 p(v[0], v[1], 0.0);
  p.z() = v.size() == 3 ? v[2] : w.surfaceHeightAt(p.x(), p.y());
  if (!w.bounds().contains(p)) n.fail("position_m", "lies outside world.bounds_m");
  // A point on a surface is on the boundary of its solid; probe just above it.
  if (w.pointOccupied(p + core::Vec3(0, 0, 1e-6))) {
    n.fail("position_m", "lies inside an obstacle or platform");
  }
  return p;
}

MapSettings readMapSettings(const ConfigNode& n) {
  MapSettings m;
  m.resolution = n.number("resolution_m", m.resolution, Range::between(0.005, 1.0));
  m.band_min = n.number("band_min_m", m.band_min, Range::between(0.0, 2.0));
  m.band_margin = n.number("band_margin_m", m.band_margin, Range::between(0.0, 2.0));
  m.inflation_radius = n.number("inflation_radius_m", m.inflation_radius, Range::between(0, 5));
  m.cost_scaling = n.number("cost_scaling", m.cost_scaling, Range::between(0.0, 100.0));
  n.finish();
  return m;
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() || base.empty() ? path : base / path;
}

}  // namespace

Scenario loadScenario(const ConfigNode& root, const std::filesystem::path& base_dir) {
  Scenario sc;
  sc.source = root.file();
  const ConfigNode meta = root.child("scenario");
  sc.name = meta.string("name");
  sc.description = meta.string("description", "");
  sc.robot_source = meta.string("robot", "m4");
  meta.finish();

  const ConfigNode wn = root.child("world");
  const ConfigNode bn = wn.child("bounds_m");
  const int bounds_line = bn.line();
  core::Aabb bounds{vec3(bn.numbers("min", 3)), vec3(bn.numbers("max", 3))};
  bn.finish();
  if (!((bounds.max.array() > bounds.min.array()).all())) {
    wn.fail("bounds_m", "max must exceed min on every axis");
  }
  if ((bounds.size().array() > 1000.0).any()) wn.fail("bounds_m", "larger than 1 km");
  const double ground = wn.number("ground_height_m", 0.0, Range::between(-100, 100));
  if (ground < bounds.min.z() || ground >= bounds.max.z()) {
    wn.fail("ground_height_m", "must lie in [bounds_m.min z, bounds_m.max z)");
  }
  std::vector<Solid> solids;
  if (auto seq = wn.optionalSequence("obstacles")) {
    for (std::size_t i = 0; i < seq->size(); ++i) {
      const ConfigNode e = seq->at(i);
      solids.push_back(readObstacle(e, ground));
      requireInside(e, "", bounds, solids.back().aabb());
      e.finish();
    }
  }
  if (auto seq = wn.optionalSequence("platforms")) {
    for (std::size_t i = 0; i < seq->size(); ++i) {
      const ConfigNode e = seq->at(i);
      solids.push_back(readBox(e, ground, true));
      requireInside(e, "", bounds, solids.back().aabb());
      e.finish();
    }
  }
  if (wn.has("point_cloud")) sc.point_cloud = resolve(base_dir, wn.string("point_cloud"));
  if (wn.has("octomap")) sc.octomap = resolve(base_dir, wn.string("octomap"));
  wn.finish();
  sc.world = World(bounds, ground, std::move(solids));

  if (sc.robot_source == "m4") {
    sc.robot = robot::builtinM4Profile();
  } else {
    sc.robot = robot::loadRobotProfileFile(resolve(base_dir, sc.robot_source));
  }

  const ConfigNode st = root.child("start");
  const core::Vec3 p = readPosition(st, sc.world);
  sc.start = core::Pose3::fromXyzYaw(p.x(), p.y(), p.z(),
                                     st.number("yaw_rad", 0.0, Range::between(-7, 7)));
  st.finish();

  const ConfigNode goals = root.sequence("goals");
  if (goals.size() == 0) goals.fail("", "expected at least one goal waypoint");
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const ConfigNode g = goals.at(i);
    Waypoint w;
    w.name = g.string("name", "wp" + std::to_string(i + 1));
    w.position = readPosition(g, sc.world);
    // A goal the robot cannot reach is refused here, not "reached" by a plan that ignores it.
    const double above = w.position.z() - sc.world.groundHeight();
    if (above > sc.robot.air.max_altitude) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "is %.2f m above the ground, over the robot's maximum altitude of %.2f m "
                    "(air.max_altitude)",
                    above, sc.robot.air.max_altitude);
      g.fail("position_m", why);
    }
    g.finish();
    sc.goals.push_back(w);
  }
  if (auto m = root.optionalChild("mapping")) sc.mapping = readMapSettings(*m);
  // OctoMap addresses voxels with 16-bit keys centred on the origin: at resolution r it holds
  // |x|, |y|, |z| < 32768 r (1638.4 m at 5 cm). Beyond, obstacles would be dropped without a
  // word (or the costmap projection would crash): refused here, naming the figures.
  const double reach = 32767.0 * sc.mapping.resolution;
  if ((bounds.min.array().abs() > reach).any() || (bounds.max.array().abs() > reach).any()) {
    char why[240];
    std::snprintf(why, sizeof why,
                  "reaches beyond OctoMap's coordinate range of +-%.1f m at mapping.resolution_m "
                  "%.3f m (16-bit voxel keys): move the world nearer the origin (a local frame) "
                  "or coarsen the resolution",
                  reach, sc.mapping.resolution);
    throw core::ConfigError(root.file(), "world.bounds_m", bounds_line, why);
  }
  root.finish();
  return sc;
}

Scenario loadScenario(const std::filesystem::path& path) {
  return loadScenario(ConfigNode::loadFile(path), path.parent_path());
}

std::vector<std::string> builtinScenarioNames() {
  return {"cast_arena", "open_field", "platform", "gap_detour", "warehouse"};
}

std::string_view builtinScenarioYaml(std::string_view name) {
  if (name == "cast_arena") return embedded::cast_arena_yaml();
  if (name == "open_field") return embedded::open_field_yaml();
  if (name == "platform") return embedded::platform_yaml();
  if (name == "gap_detour") return embedded::gap_detour_yaml();
  if (name == "warehouse") return embedded::warehouse_yaml();
  throw std::invalid_argument("unknown builtin scenario '" + std::string(name) + "'");
}

Scenario loadBuiltinScenario(std::string_view name) {
  const std::string_view text = builtinScenarioYaml(name);
  return loadScenario(ConfigNode::loadString(text, "<builtin " + std::string(name) + ">"), {});
}

Scenario loadScenarioByNameOrPath(const std::string& name_or_path) {
  for (const auto& n : builtinScenarioNames()) {
    // A builtin name means the builtin unless a scenario *file* of that name is here (a folder
    // called cast_arena does not hide it).
    if (n == name_or_path && !std::filesystem::is_regular_file(name_or_path))
      return loadBuiltinScenario(n);
  }
  const std::filesystem::path path(name_or_path);
  if (!std::filesystem::exists(path)) {
    std::string names;
    for (const auto& n : builtinScenarioNames())
      names += (names.empty() ? "" : ", ") + n;
    throw core::ConfigError(name_or_path, "", 0,
                            "no such file and not a builtin scenario (" + names + ")");
  }
  return loadScenario(path);
}

}  // namespace morphnav::world
