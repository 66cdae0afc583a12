# MCU link: codec and firmware (labelled sanitize: parsers/codecs), host <-> simulated MCU
# (in memory and over a real pty), and the firmware's no-allocation link check.
morphnav_add_test(test_mcu_codec
  SOURCES test_mcu_codec.cpp test_mcu_firmware.cpp
  DEPS morphnav::mcu_firmware
  LABELS sanitize)
morphnav_add_test(test_mcu_link
  SOURCES test_mcu_driver.cpp test_mcu_pty.cpp test_mcu_vehicle.cpp
  DEPS morphnav::mcu morphnav::sim_mcu morphnav::transport
  LABELS sanitize)

# The no-allocation check must fail when the firmware allocates: build canaries that add a
# `new`, a malloc() and a std::vector to the firmware and expect the link to fail on exactly that.
foreach(canary new malloc vector)
  morphnav_mcu_link_check(mcu_firmware_canary_${canary} EXCLUDE_FROM_ALL
    EXTRA_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/firmware_canary.cpp)
  string(TOUPPER ${canary} upper)
  target_compile_definitions(mcu_firmware_canary_${canary} PRIVATE CANARY_${upper})
  add_test(NAME mcu_firmware.no_alloc_check_catches_${canary}
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target mcu_firmware_canary_${canary})
endforeach()
set_tests_properties(mcu_firmware.no_alloc_check_catches_new mcu_firmware.no_alloc_check_catches_malloc
  mcu_firmware.no_alloc_check_catches_vector PROPERTIES RESOURCE_LOCK mcu_canary_build)
set_tests_properties(mcu_firmware.no_alloc_check_catches_new PROPERTIES
  PASS_REGULAR_EXPRESSION "undefined reference to `operator new")
set_tests_properties(mcu_firmware.no_alloc_check_catches_malloc PROPERTIES
  PASS_REGULAR_EXPRESSION "undefined reference to `malloc'")
set_tests_properties(mcu_firmware.no_alloc_check_catches_vector PROPERTIES
  PASS_REGULAR_EXPRESSION "undefined reference to `operator new")
