# MCU link codec throughput (Google Benchmark):
#   build/release/bench/drivers/mcu/bench_mcu_codec, or `morphnav bench mcu`
morphnav_add_gbench(bench_mcu_codec
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_mcu_codec.cpp
  DEPS morphnav::mcu_firmware)
