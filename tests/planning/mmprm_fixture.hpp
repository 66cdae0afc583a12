#pragma once
// Shared set-up for MM-PRM tests: a scenario's map stack, validators, energy model and context.

#include <memory>
#include <sstream>

#include "mapping/scenario_maps.hpp"
#include "planning/mm_prm.hpp"
#include "planning/multimodal_astar.hpp"
#include "world/scenario.hpp"

namespace morphnav::testutil {

struct MmPrmWorld {
  world::Scenario sc;
  mapping::ScenarioMaps maps;
  std::unique_ptr<robot::EnergyModel> energy;
  std::unique_ptr<planning::GroundMotionValidator> ground;
  std::unique_ptr<planning::AirMotionValidator> air;
  planning::MmPrmContext ctx;

  explicit MmPrmWorld(world::Scenario scenario)
      : sc(std::move(scenario)), maps(mapping::buildScenarioMaps(sc)) {
    energy = std::make_unique<robot::EnergyModel>(sc.robot);
    ground = std::make_unique<planning::GroundMotionValidator>(maps.costmap, *maps.surfaces);
    // The radius MultiModalPlanner uses: the bounding sphere and the tracking margin.
    air = std::make_unique<planning::AirMotionValidator>(
        *maps.distance_field,
        sc.robot.uas.boundingSphereRadius() + planning::MmPrmParams{}.air_clearance_margin_m);
    ctx.ground = ground.get();
    ctx.air = air.get();
    ctx.energy = energy.get();
    ctx.bounds = sc.world.bounds();
    ctx.ground_height = sc.world.groundHeight();
  }
  static std::unique_ptr<MmPrmWorld> builtin(const std::string& name) {
    return std::make_unique<MmPrmWorld>(world::loadBuiltinScenario(name));
  }
  static std::unique_ptr<MmPrmWorld> fromYaml(const std::string& yaml) {
    return std::make_unique<MmPrmWorld>(
        world::loadScenario(core::ConfigNode::loadString(yaml, "<test scenario>"), "."));
  }
};

}  // namespace morphnav::testutil
