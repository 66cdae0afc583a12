# MAVLink 2 codec, parser, signing and the ArduCopter guided-mode client (see README.md).
find_package(OpenSSL REQUIRED)
morphnav_add_library(mavlink
  SOURCES field_layout.cpp registry.cpp frame.cpp signing.cpp parser.cpp enums.cpp ardupilot_client.cpp
  DEPS morphnav::core morphnav::robot morphnav::transport
  PRIVATE_DEPS OpenSSL::Crypto)
