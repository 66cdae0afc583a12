morphnav_add_test(test_sim
  SOURCES test_ground.cpp test_air.cpp test_morph.cpp test_battery.cpp test_imu.cpp
          test_camera.cpp test_simulation.cpp
  DEPS morphnav::sim
  LABELS sanitize)
# The SLAM camera model built from the robot profile (apps/slam_camera.cpp) against the renderer.
morphnav_add_test(test_sim_slam_camera
  SOURCES test_slam_camera.cpp ${PROJECT_SOURCE_DIR}/apps/slam_camera.cpp
  DEPS morphnav::sim morphnav::slam)
target_include_directories(test_sim_slam_camera PRIVATE ${PROJECT_SOURCE_DIR}/apps)
