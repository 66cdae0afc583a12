#pragma once
// Built-in scenarios' maps and planners, built once per test binary and shared by its tests.

#include <algorithm>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "stack/sim_runner.hpp"

namespace morphnav::testing {

inline stack::MissionWorld& builtinWorld(const std::string& name) {
  static std::map<std::string, std::unique_ptr<stack::MissionWorld>> worlds;
  auto& w = worlds[name];
  if (!w) w = std::make_unique<stack::MissionWorld>(world::loadBuiltinScenario(name));
  return *w;
}

inline stack::MissionWorld& castArena() {
  return builtinWorld("cast_arena");
}

/// Positions (x, y, z) of a run's trajectory.csv (header t_s,x,y,z,...).
inline std::vector<core::Vec3> trajectoryPositions(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<core::Vec3> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    double v[4] = {0, 0, 0, 0};
    int c = 0;
    for (; c <= 3 && std::getline(row, cell, ','); ++c)
      v[c] = std::stod(cell);
    if (c == 4) out.emplace_back(v[1], v[2], v[3]);
  }
  return out;
}

inline double maxTrajectoryZ(const std::string& csv) {
  double z_max = -1e9;
  for (const auto& p : trajectoryPositions(csv))
    z_max = std::max(z_max, p.z());
  return z_max;
}

}  // namespace morphnav::testing
