# Byte transports (UDP, serial/termios, pty). Sources are picked up by glob so that each
# transport can be added without touching this file.
file(GLOB transport_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(transport_sources)
  morphnav_add_library(transport SOURCES ${transport_sources} DEPS morphnav::core)
endif()
