# Mapping benchmarks (Google Benchmark; peer: Debian's dynamicEDT3D). Figures: src/mapping/README.md.
find_package(dynamicEDT3D REQUIRED)
add_executable(bench_mapping bench_mapping.cpp)
target_link_libraries(bench_mapping PRIVATE morphnav::mapping morphnav::world benchmark::benchmark
                                            ${DYNAMICEDT3D_LIBRARIES})
target_include_directories(bench_mapping SYSTEM PRIVATE ${DYNAMICEDT3D_INCLUDE_DIRS})
morphnav_target_options(bench_mapping)
