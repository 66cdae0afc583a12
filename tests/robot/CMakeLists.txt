morphnav_add_test(test_robot
  SOURCES test_energy_model.cpp test_robot_profile.cpp
  DEPS morphnav::robot)
