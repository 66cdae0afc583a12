# Mission executive end to end: simulator + real MAVLink (UDP) and MCU (pty) drivers.
morphnav_add_test(test_mission
  SOURCES test_mission_scenarios.cpp test_paper_experiment.cpp test_failsafes.cpp
          test_fault_spec.cpp
  DEPS morphnav::mission)
