# Simulated MCU: the firmware core over a pty, on a simulated robot (SimBaseHardware).
morphnav_add_library(sim_mcu
  SOURCES kinematic_base.cpp simulated_mcu.cpp
  DEPS morphnav::mcu morphnav::mcu_firmware morphnav::transport morphnav::robot morphnav::core)
