# Mapping benchmarks (Google Benchmark; peer: Debian's dynamicEDT3D). Figures: src/mapping/README.md.
find_package(dynamicEDT3D REQUIRED)
morphnav_add_gbench(bench_mapping
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_mapping.cpp
  DEPS morphnav::mapping morphnav::world ${DYNAMICEDT3D_LIBRARIES}
  SYSTEM_INCLUDES ${DYNAMICEDT3D_INCLUDE_DIRS})
