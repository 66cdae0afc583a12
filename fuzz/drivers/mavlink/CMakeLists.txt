morphnav_add_fuzzer(mavlink_parser_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mavlink_parser_fuzz.cpp
  DEPS morphnav::mavlink
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mavlink_parser_fuzz)
