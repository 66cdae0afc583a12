# Codec and parser tests also run under ASan + UBSan (label sanitize).
morphnav_add_test(test_mavlink_codec
  SOURCES test_codec.cpp test_parser.cpp test_signing.cpp
  DEPS morphnav::mavlink
  LABELS sanitize)
morphnav_add_test(test_mavlink_udp
  SOURCES test_udp.cpp
  DEPS morphnav::transport)
# Guided-mode client against the simulated ArduCopter over loopback UDP (also under ASan: it
# runs the simulator).
morphnav_add_test(test_mavlink_guided
  SOURCES test_guided_sequence.cpp
  DEPS morphnav::mavlink morphnav::sim_fc morphnav::sim
  LABELS sanitize)
# Interop with node-mavlink 2.3.0 (tests/interop, installed by scripts/bootstrap.sh).
morphnav_add_test(test_mavlink_interop
  SOURCES test_interop.cpp
  DEPS morphnav::mavlink nlohmann_json::nlohmann_json
  LABELS interop)
# Vision pose to the autopilot: wire bytes, and the simulated ArduCopter fusing it (EK3 ExtNav).
morphnav_add_test(test_mavlink_vision
  SOURCES test_vision.cpp
  DEPS morphnav::mavlink morphnav::sim_fc morphnav::sim)
