morphnav_add_test(test_sim
  SOURCES test_ground.cpp test_air.cpp test_morph.cpp test_battery.cpp test_imu.cpp
          test_camera.cpp test_simulation.cpp
  DEPS morphnav::sim morphnav::control
  LABELS sanitize)
# The simulated ArduCopter's ExternalNav estimate (sim/fc).
morphnav_add_test(test_sim_fc
  SOURCES test_ext_nav.cpp
  DEPS morphnav::sim_fc)
# The tiled camera renderer against brute-force references, bit for bit (640x480 frames: a few
# seconds, so not in the sanitizer set).
morphnav_add_test(test_camera_exact
  SOURCES test_camera_exact.cpp
  DEPS morphnav::sim morphnav::world)
# Camera frame timing + output checksum (a measurement tool, not a CTest test):
#   build/<dir>/tests/sim/camera_frame_timing [repeats] [width] [height] [threads]
add_executable(camera_frame_timing camera_frame_timing.cpp)
target_link_libraries(camera_frame_timing PRIVATE morphnav::sim morphnav::world)
morphnav_target_options(camera_frame_timing)
