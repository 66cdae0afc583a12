# Simulated MCU: the firmware core over a pty, on a simulated robot (SimBaseHardware):
# VehicleBaseHardware adapts the simulator's sim::Vehicle; KinematicBase is a stand-in for
# link tests that need no physics.
morphnav_add_library(sim_mcu
  SOURCES kinematic_base.cpp simulated_mcu.cpp
  DEPS morphnav::mcu morphnav::mcu_firmware morphnav::transport morphnav::sim morphnav::robot
       morphnav::core)
