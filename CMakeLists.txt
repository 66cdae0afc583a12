cmake_minimum_required(VERSION 3.25)
project(morphnav VERSION 0.1.0 LANGUAGES CXX)

# morphnav: autonomy stack for ground-aerial morphing robots (see README.md, docs/).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MORPHNAV_WERROR "Treat warnings as errors (CI)" OFF)
option(MORPHNAV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MORPHNAV_BUILD_TESTS "Build unit and integration tests" ON)
option(MORPHNAV_BUILD_BENCH "Build benchmarks" ON)
option(MORPHNAV_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

include(cmake/MorphnavHelpers.cmake)
include(cmake/Dependencies.cmake)

# Folders follow the data flow: sense -> map -> plan -> execute -> act.
# Each folder is one library target morphnav::<folder>; a folder that does not exist yet is skipped.
set(MORPHNAV_FOLDERS core robot world mapping planning control slam drivers sim mission bridge stack)
foreach(folder IN LISTS MORPHNAV_FOLDERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${folder}/CMakeLists.txt)
    add_subdirectory(src/${folder})
  endif()
endforeach()

# Layering checks (DESIGN.md): the executive sees the robot only through interfaces, and the SLAM
# knows nothing of the simulator or the executive.
morphnav_forbid_links(morphnav_mission FORBIDDEN morphnav_sim morphnav_sim_fc morphnav_sim_mcu
                      morphnav_mavlink morphnav_mcu morphnav_transport morphnav_stack)
morphnav_forbid_links(morphnav_slam FORBIDDEN morphnav_sim morphnav_mission morphnav_robot
                      morphnav_world)

add_subdirectory(apps)

if(MORPHNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MORPHNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MORPHNAV_BUILD_TESTS OR MORPHNAV_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
