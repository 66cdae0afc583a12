morphnav_add_fuzzer(mcap_reader_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader_fuzz.cpp
  DEPS morphnav::bridge
  CORPUS ${PROJECT_SOURCE_DIR}/tests/data/mcap)
