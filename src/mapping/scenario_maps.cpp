#include "mapping/scenario_maps.hpp"

#include "mapping/point_cloud_io.hpp"

namespace morphnav::mapping {

ScenarioMaps buildScenarioMaps(const world::Scenario& sc, ScenarioMapLayers layers) {
  OccupancyMap occupancy(sc.mapping.resolution);
  std::size_t cloud_points = 0;
  try {
    if (sc.octomap) {
      occupancy = OccupancyMap::loadBt(*sc.octomap);
    } else {
      occupancy.fillFromWorld(sc.world, true);
    }
    if (sc.point_cloud) {
      const PointCloud cloud = readPointCloudFile(*sc.point_cloud);
      cloud_points = cloud.size();
      occupancy.insertOccupiedPoints(cloud);
    }
  } catch (const PointCloudError& e) {
    throw MapInputError(e.what());
  } catch (const std::runtime_error& e) {
    throw MapInputError(e.what());  // unreadable .bt
  }
  CostmapBuilder costmap(sc.world.bounds(), sc.world.groundHeight(),
                         CostmapParams::fromProfile(sc.robot, sc.mapping));
  costmap.build(occupancy);
  ScenarioMaps maps{std::move(occupancy), std::move(costmap), std::nullopt, std::nullopt,
                    cloud_points};
  if (layers.surfaces) {
    maps.surfaces = DrivableSurfaces::extract(maps.costmap, sc.robot.ugv.circumscribedRadius());
  }
  if (layers.distance_field) {
    maps.distance_field = DistanceField::fromMap(maps.occupancy, sc.world.bounds());
  }
  return maps;
}

}  // namespace morphnav::mapping
