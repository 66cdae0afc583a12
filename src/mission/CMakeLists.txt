# Mission executive (state machine, policies, failsafes) and the simulation runner that wires
# it to the simulator through the real MAVLink and MCU drivers.
morphnav_add_library(mission
  SOURCES mission_types.cpp executive.cpp executive_ground.cpp executive_air.cpp
          energy_prediction.cpp sim_pose_localization.cpp sim_runner.cpp run_summary.cpp
  DEPS morphnav::core morphnav::robot morphnav::world morphnav::mapping morphnav::planning
       morphnav::control morphnav::mavlink morphnav::mcu morphnav::transport morphnav::sim
       morphnav::sim_fc morphnav::sim_mcu nlohmann_json::nlohmann_json)
