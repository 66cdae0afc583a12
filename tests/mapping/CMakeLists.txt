morphnav_add_test(test_mapping
  SOURCES test_costmap.cpp test_surfaces.cpp test_distance_field.cpp
  DEPS morphnav::mapping)
