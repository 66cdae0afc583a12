morphnav_add_library(world
  SOURCES world.cpp
  DEPS morphnav::core)
