# The codec, firmware and driver sources are compiled into the fuzzer itself (not linked from
# morphnav::mcu) so that libFuzzer's coverage instrumentation sees the code under test.
set(mcu_src ${PROJECT_SOURCE_DIR}/src/drivers/mcu)
morphnav_add_fuzzer(mcu_decoder_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mcu_decoder_fuzz.cpp
          ${mcu_src}/firmware/cobs.cpp ${mcu_src}/firmware/crc16.cpp ${mcu_src}/firmware/frame.cpp
          ${mcu_src}/firmware/mcu_core.cpp ${mcu_src}/firmware/messages.cpp
          ${mcu_src}/mcu_base_controller.cpp
  DEPS morphnav::robot morphnav::core
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mcu_decoder_fuzz)
