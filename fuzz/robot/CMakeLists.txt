morphnav_add_fuzzer(robot_profile_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/robot_profile_fuzz.cpp
  DEPS morphnav::robot
  CORPUS ${PROJECT_SOURCE_DIR}/tests/data/bad)
