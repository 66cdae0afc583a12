morphnav_add_test(test_mapping
  SOURCES test_costmap.cpp
  DEPS morphnav::mapping)
