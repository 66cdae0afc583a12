find_package(Boost REQUIRED COMPONENTS graph)
morphnav_add_test(test_planning
  SOURCES test_grid_astar.cpp test_grid_smoother_replan.cpp test_mmprm.cpp
  DEPS morphnav::planning Boost::graph)
target_include_directories(test_planning PRIVATE ${PROJECT_SOURCE_DIR}/tests)
