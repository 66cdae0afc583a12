# Simulator. The core vehicle/sensor library is defined below by the simulator; the simulated
# flight controller (MAVLink endpoint) and simulated MCU live in their own sub-folders.

foreach(sub fc mcu)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
