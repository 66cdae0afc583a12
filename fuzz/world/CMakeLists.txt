morphnav_add_fuzzer(scenario_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scenario_fuzz.cpp
  DEPS morphnav::world
  CORPUS ${PROJECT_SOURCE_DIR}/tests/data/bad_scenarios)
