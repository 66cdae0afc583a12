morphnav_add_library(planning
  SOURCES grid_astar.cpp grid_path_smoother.cpp replan_policy.cpp
  DEPS morphnav::core morphnav::robot morphnav::mapping)
