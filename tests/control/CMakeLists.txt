morphnav_add_test(test_control
  SOURCES test_footprint.cpp test_dwa.cpp
  DEPS morphnav::control morphnav::planning)
target_include_directories(test_control PRIVATE ${PROJECT_SOURCE_DIR}/tests)
