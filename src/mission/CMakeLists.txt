# Mission executive (state machine, policies, failsafes). It reaches the robot only through the
# robot:: interfaces: it links no simulator and no driver (checked at configure time, see the
# top-level CMakeLists.txt). The simulation harness lives in src/stack.
morphnav_add_library(mission
  SOURCES mission_types.cpp executive.cpp executive_ground.cpp executive_air.cpp
          energy_prediction.cpp
  DEPS morphnav::core morphnav::robot morphnav::world morphnav::mapping morphnav::planning
       morphnav::control)
