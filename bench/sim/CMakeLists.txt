# Simulator benchmarks (Google Benchmark, Release). Figures: src/sim/README.md.
morphnav_add_gbench(bench_sim
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_sim.cpp
  DEPS morphnav::sim morphnav::world)
