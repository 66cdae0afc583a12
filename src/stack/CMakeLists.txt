# The composition layer: wires a concrete robot into the executive. Today the simulated one:
# sim::Simulation + SimArduCopter over loopback UDP and the simulated MCU over a pty, reached
# through the real MAVLink and MCU drivers; perception from ground truth or from the SLAM on the
# simulated camera.
morphnav_add_library(stack
  SOURCES online_map.cpp sim_pose_localization.cpp sim_runner.cpp run_summary.cpp run_recorder.cpp run_report.cpp slam_camera.cpp flight_tracking.cpp
          slam_localization.cpp
  DEPS morphnav::mission morphnav::slam morphnav::mavlink morphnav::mcu morphnav::transport
       morphnav::sim morphnav::sim_fc morphnav::sim_mcu morphnav::bridge nlohmann_json::nlohmann_json)
