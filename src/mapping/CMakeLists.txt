find_package(octomap REQUIRED)
morphnav_add_library(mapping
  SOURCES costmap_2d.cpp occupancy_map.cpp costmap_builder.cpp drivable_surfaces.cpp distance_field.cpp sphere_clearance.cpp point_cloud_io.cpp point_cloud_write.cpp
    scenario_maps.cpp live_map.cpp
  DEPS morphnav::core morphnav::robot morphnav::world
  PRIVATE_DEPS ${OCTOMAP_LIBRARIES})
target_include_directories(morphnav_mapping SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(morphnav_mapping PUBLIC ${OCTOMAP_LIBRARIES})
