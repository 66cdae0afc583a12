morphnav_add_test(test_world
  SOURCES test_world_raycast.cpp
  DEPS morphnav::world)
