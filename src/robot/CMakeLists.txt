morphnav_add_library(robot
  SOURCES base_controller.cpp command_status.cpp energy_model.cpp locomotion_mode.cpp robot_profile.cpp
  DEPS morphnav::core)
morphnav_embed_text(morphnav_robot m4_profile_yaml ${PROJECT_SOURCE_DIR}/config/m4.yaml)
