# Byte transports. Each transport's test is its own executable so that they can land separately.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_serial_pty.cpp)
  morphnav_add_test(test_transport_serial
    SOURCES test_serial_pty.cpp
    DEPS morphnav::transport
    LABELS sanitize)
endif()
foreach(extra IN ITEMS test_udp_socket)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra}.cpp)
    morphnav_add_test(${extra} SOURCES ${extra}.cpp DEPS morphnav::transport)
  endif()
endforeach()
