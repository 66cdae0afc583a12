# Benchmarks against peer libraries (Google Benchmark); see bench/README.md.
# morphnav_add_gbench(<name> SOURCES ... DEPS ...): the benchmarks as an object library
# <name>_suite (linked by morphnav-bench too, apps/CMakeLists.txt) and the stand-alone program
# <name> for profiling.
function(morphnav_add_gbench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;SYSTEM_INCLUDES" ${ARGN})
  add_library(${name}_suite OBJECT ${ARG_SOURCES})
  target_link_libraries(${name}_suite PUBLIC ${ARG_DEPS} benchmark::benchmark)
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${name}_suite SYSTEM PUBLIC ${ARG_SYSTEM_INCLUDES})
  endif()
  morphnav_target_options(${name}_suite)
  add_executable(${name} ${PROJECT_SOURCE_DIR}/bench/gbench_main.cpp)
  target_link_libraries(${name} PRIVATE ${name}_suite)
  morphnav_target_options(${name})
endfunction()

foreach(folder IN LISTS MORPHNAV_FOLDERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
