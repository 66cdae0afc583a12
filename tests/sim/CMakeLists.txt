morphnav_add_test(test_sim
  SOURCES test_ground.cpp test_air.cpp test_morph.cpp test_battery.cpp test_imu.cpp
          test_camera.cpp test_simulation.cpp
  DEPS morphnav::sim
  LABELS sanitize)
# The simulated ArduCopter's ExternalNav estimate (sim/fc).
morphnav_add_test(test_sim_fc
  SOURCES test_ext_nav.cpp
  DEPS morphnav::sim_fc)
