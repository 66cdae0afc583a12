morphnav_add_test(test_sim
  SOURCES test_ground.cpp test_air.cpp test_morph.cpp test_battery.cpp test_imu.cpp
          test_camera.cpp test_simulation.cpp
  DEPS morphnav::sim
  LABELS sanitize)
