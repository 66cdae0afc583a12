morphnav_add_fuzzer(mcu_decoder_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mcu_decoder_fuzz.cpp
  DEPS morphnav::mcu
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mcu_decoder_fuzz)
