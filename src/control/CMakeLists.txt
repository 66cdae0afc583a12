morphnav_add_library(control
  SOURCES footprint_checker.cpp dwa_local_planner.cpp flight_trajectory.cpp
  DEPS morphnav::core morphnav::robot morphnav::mapping)
