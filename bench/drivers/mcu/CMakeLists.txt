# MCU link codec throughput (Google Benchmark): build/mcu/bench/drivers/mcu/bench_mcu_codec
add_executable(bench_mcu_codec bench_mcu_codec.cpp)
target_link_libraries(bench_mcu_codec PRIVATE morphnav::mcu_firmware benchmark::benchmark)
morphnav_target_options(bench_mcu_codec)
