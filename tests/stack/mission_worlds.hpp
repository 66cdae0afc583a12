#pragma once
// Built-in scenarios' maps and planners, built once per test binary and shared by its tests.

#include <map>
#include <memory>
#include <string>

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

}  // namespace morphnav::testing
