#pragma once
// The map stack of a scenario, built the one way every command and the executive need it:
// 3D occupancy (recorded OctoMap, else scenario geometry; plus a recorded point cloud), the
// 2.5D costmap with inflation, the drivable surfaces and the 3D distance field.

#include <optional>
#include <stdexcept>

#include "mapping/costmap_builder.hpp"
#include "mapping/distance_field.hpp"
#include "mapping/drivable_surfaces.hpp"
#include "mapping/occupancy_map.hpp"
#include "world/scenario.hpp"

namespace morphnav::mapping {

/// A scenario's map data could not be read (point cloud, .bt): names the file and the reason.
class MapInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScenarioMapLayers {
  bool surfaces = true;
  bool distance_field = true;
};

struct ScenarioMaps {
  OccupancyMap occupancy;
  CostmapBuilder costmap;
  std::optional<DrivableSurfaces> surfaces;
  std::optional<DistanceField> distance_field;
  std::size_t cloud_points = 0;  ///< points inserted from the scenario's point-cloud file
};

/// Builds the requested layers. Throws MapInputError for unreadable recorded map data.
ScenarioMaps buildScenarioMaps(const world::Scenario& scenario, ScenarioMapLayers layers = {});

}  // namespace morphnav::mapping
