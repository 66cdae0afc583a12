morphnav_add_test(test_bridge
  SOURCES test_mcap.cpp test_foxglove.cpp test_http_file_server.cpp
  DEPS morphnav::bridge
  LABELS sanitize)
