# MAVLink codec throughput (Google Benchmark; build Release):
#   build/mavlink-release/bench/drivers/mavlink/bench_mavlink_codec
add_executable(bench_mavlink_codec bench_mavlink_codec.cpp)
target_link_libraries(bench_mavlink_codec PRIVATE morphnav::mavlink benchmark::benchmark)
morphnav_target_options(bench_mavlink_codec)
