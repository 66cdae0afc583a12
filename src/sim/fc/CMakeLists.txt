# Simulated ArduCopter (MAVLink endpoint) and the adapter from the simulator's vehicle.
morphnav_add_library(sim_fc
  SOURCES sim_arducopter.cpp vehicle_airframe.cpp
  DEPS morphnav::core morphnav::mavlink morphnav::transport morphnav::sim)
