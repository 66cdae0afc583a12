# Drivers: byte transports, the MAVLink flight-controller link, the MCU serial link.
foreach(sub transport mavlink mcu)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
