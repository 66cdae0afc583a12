# Codec and parser tests also run under ASan + UBSan (label sanitize).
morphnav_add_test(test_mavlink_codec
  SOURCES test_codec.cpp test_parser.cpp test_signing.cpp
  DEPS morphnav::mavlink
  LABELS sanitize)
morphnav_add_test(test_mavlink_udp
  SOURCES test_udp.cpp
  DEPS morphnav::transport)
