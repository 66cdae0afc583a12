morphnav_add_test(test_mavlink_codec
  SOURCES test_codec.cpp
  DEPS morphnav::mavlink
  LABELS sanitize)
