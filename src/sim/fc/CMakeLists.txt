# Simulated ArduCopter (MAVLink endpoint) and the adapter from the simulator's vehicle.
morphnav_add_library(sim_fc
  SOURCES sim_arducopter.cpp sim_arducopter_nav.cpp ext_nav_estimate.cpp vehicle_airframe.cpp
  DEPS morphnav::core morphnav::mavlink morphnav::transport morphnav::sim)
