find_package(Boost REQUIRED COMPONENTS graph)
morphnav_add_test(test_planning
  SOURCES test_grid_astar.cpp test_grid_smoother_replan.cpp test_mmprm.cpp test_lazy_roadmap.cpp test_plan_refinement.cpp
  DEPS morphnav::planning Boost::graph)
target_include_directories(test_planning PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The oracle comparison is its own executable: it runs dense lattice searches for a few seconds
# and should not hold up the fast planning tests (ctest runs the two in parallel).
morphnav_add_test(test_mmprm_oracle
  SOURCES test_mmprm_oracle.cpp
  DEPS morphnav::planning morphnav::mapping morphnav::world)
target_include_directories(test_mmprm_oracle PRIVATE ${PROJECT_SOURCE_DIR}/tests)
