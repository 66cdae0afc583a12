# Simulator benchmarks (Google Benchmark, Release). Figures: src/sim/README.md.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE morphnav::sim morphnav::world benchmark::benchmark)
morphnav_target_options(bench_sim)
