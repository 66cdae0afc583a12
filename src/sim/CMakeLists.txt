# Simulator. The core vehicle/sensor library is defined below by the simulator; the simulated
# flight controller (MAVLink endpoint) and simulated MCU live in their own sub-folders.

foreach(sub fc mcu)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

morphnav_add_library(sim
  SOURCES air_vehicle.cpp battery_sim.cpp ground_vehicle.cpp imu_sim.cpp joints.cpp
          rgbd_camera.cpp scripted_mission.cpp sim_events.cpp sim_params.cpp simulation.cpp texture.cpp vehicle.cpp
  DEPS morphnav::core morphnav::robot morphnav::world Threads::Threads)
