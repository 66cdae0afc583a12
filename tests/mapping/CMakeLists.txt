morphnav_add_test(test_mapping
  SOURCES test_costmap.cpp test_surfaces.cpp test_distance_field.cpp test_sphere_clearance.cpp
    test_octomap_insert.cpp
  DEPS morphnav::mapping)
# Parsers run under ASan + UBSan too.
morphnav_add_test(test_point_cloud_io
  SOURCES test_point_cloud_io.cpp
  DEPS morphnav::mapping
  LABELS sanitize)
morphnav_add_test(test_cli_map
  SOURCES test_cli_map.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_map PRIVATE MORPHNAV_EXE="$<TARGET_FILE:morphnav>")
add_dependencies(test_cli_map morphnav)
morphnav_add_test(test_live_map
  SOURCES test_live_map.cpp
  DEPS morphnav::mapping morphnav::planning)
# Measurement (not a test): live-map update cost vs a full rebuild; see src/mapping/README.md.
add_executable(live_map_measure live_map_measure.cpp)
target_link_libraries(live_map_measure PRIVATE morphnav::mapping)
morphnav_target_options(live_map_measure)
