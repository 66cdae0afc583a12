morphnav_add_library(mapping
  SOURCES costmap_2d.cpp
  DEPS morphnav::core)
