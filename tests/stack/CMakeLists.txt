# Missions end to end (the composition layer): simulator + real MAVLink (UDP) and MCU (pty) drivers.
morphnav_add_test(test_mission
  SOURCES test_mission_scenarios.cpp test_paper_experiment.cpp test_failsafes.cpp
          test_fault_spec.cpp test_slam_mission.cpp test_online_map_mission.cpp
          test_generated_worlds.cpp
  DEPS morphnav::stack)
# The SLAM camera model built from the robot profile (stack/slam_camera) against the renderer.
morphnav_add_test(test_stack_slam_camera
  SOURCES test_slam_camera.cpp
  DEPS morphnav::stack)
