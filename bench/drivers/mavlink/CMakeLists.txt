# MAVLink codec throughput (Google Benchmark; Release):
#   build/release/bench/drivers/mavlink/bench_mavlink_codec, or `morphnav bench mavlink`
morphnav_add_gbench(bench_mavlink_codec
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_mavlink_codec.cpp
  DEPS morphnav::mavlink)
