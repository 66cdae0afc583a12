morphnav_add_fuzzer(point_cloud_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/point_cloud_fuzz.cpp
  DEPS morphnav::mapping
  CORPUS ${PROJECT_SOURCE_DIR}/tests/data/point_clouds)
