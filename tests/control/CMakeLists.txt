morphnav_add_test(test_control
  SOURCES test_footprint.cpp test_dwa.cpp test_ground_scenarios.cpp test_flight_trajectory.cpp
  DEPS morphnav::control morphnav::planning morphnav::mapping)
target_include_directories(test_control PRIVATE ${PROJECT_SOURCE_DIR}/tests)
