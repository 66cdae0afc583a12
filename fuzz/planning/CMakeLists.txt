morphnav_add_fuzzer(roadmap_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/roadmap_fuzz.cpp
  DEPS morphnav::planning
  CORPUS ${PROJECT_SOURCE_DIR}/tests/data/roadmaps)
