morphnav_add_fuzzer(tum_list_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tum_list_fuzz.cpp
  DEPS morphnav::slam_dataset
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
