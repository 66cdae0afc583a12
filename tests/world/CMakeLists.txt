morphnav_add_test(test_world
  SOURCES test_world_raycast.cpp test_scenario.cpp
  DEPS morphnav::world
  LABELS sanitize)
