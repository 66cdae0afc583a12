# MCU serial link (docs/mcu-protocol.md).
#  morphnav::mcu_firmware  portable firmware core + protocol codec (no heap, exceptions or RTTI)
#  morphnav::mcu           host driver: robot::BaseController over a drivers::ByteStream
set(mcu_firmware_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware/cobs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware/crc16.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware/frame.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware/mcu_core.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware/messages.cpp)
set(mcu_firmware_flags -fno-exceptions -fno-rtti -fno-threadsafe-statics)

morphnav_add_library(mcu_firmware SOURCES ${mcu_firmware_sources})
target_compile_options(morphnav_mcu_firmware PRIVATE ${mcu_firmware_flags})

# morphnav_mcu_link_check(<target> [EXTRA_SOURCES ...] [EXCLUDE_FROM_ALL]): links the firmware
# objects freestanding (-nostdlib, no sanitizers, no stack protector) with only the stubs in
# firmware/no_alloc_check.cpp, so operator new / malloc / exceptions are undefined references
# and fail the build. The objects are linked directly (not from an archive), so every function
# is checked, used or not. Defined here, also used by tests/drivers/mcu (canaries).
function(morphnav_mcu_link_check target)
  cmake_parse_arguments(ARG "EXCLUDE_FROM_ALL" "" "EXTRA_SOURCES" ${ARGN})
  set(dir ${PROJECT_SOURCE_DIR}/src/drivers/mcu/firmware)
  set(exclude "")
  if(ARG_EXCLUDE_FROM_ALL)
    set(exclude EXCLUDE_FROM_ALL)
  endif()
  add_executable(${target} ${exclude} ${dir}/cobs.cpp ${dir}/crc16.cpp ${dir}/frame.cpp
    ${dir}/mcu_core.cpp ${dir}/messages.cpp ${dir}/no_alloc_check.cpp ${ARG_EXTRA_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti -fno-threadsafe-statics
    -ffreestanding -fno-stack-protector -fno-sanitize=all -fno-pie -Wall -Wextra -Wpedantic)
  if(MORPHNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # Replace (not append to) the directory's link options, which may carry -fsanitize=...
  set_property(TARGET ${target} PROPERTY LINK_OPTIONS -nostdlib -nostartfiles -static -no-pie)
  set_property(TARGET ${target} PROPERTY POSITION_INDEPENDENT_CODE OFF)
endfunction()

morphnav_mcu_link_check(mcu_firmware_no_alloc_check)

morphnav_add_library(mcu
  SOURCES mcu_base_controller.cpp
  DEPS morphnav::mcu_firmware morphnav::robot morphnav::core)

# With an ARM cross compiler installed (Debian: gcc-arm-none-eabi), also build the firmware for
# the Arduino Due's SAM3X8E (Cortex-M3) freestanding, so the portable subset stays portable.
find_program(MORPHNAV_ARM_GXX arm-none-eabi-g++)
if(MORPHNAV_ARM_GXX)
  set(arm_flags -std=c++20 -mcpu=cortex-m3 -mthumb -Os -ffreestanding -fno-exceptions -fno-rtti
      -fno-threadsafe-statics -Wall -Wextra -Wpedantic -Werror -I${PROJECT_SOURCE_DIR}/src)
  set(arm_objects "")
  foreach(src cobs crc16 frame mcu_core messages no_alloc_check)
    set(obj ${CMAKE_CURRENT_BINARY_DIR}/cortex_m3/${src}.o)
    add_custom_command(OUTPUT ${obj}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/cortex_m3
      COMMAND ${MORPHNAV_ARM_GXX} ${arm_flags} -c ${CMAKE_CURRENT_SOURCE_DIR}/firmware/${src}.cpp -o ${obj}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/${src}.cpp
      IMPLICIT_DEPENDS CXX ${CMAKE_CURRENT_SOURCE_DIR}/firmware/${src}.cpp
      COMMENT "Cortex-M3: ${src}.cpp" VERBATIM)
    list(APPEND arm_objects ${obj})
  endforeach()
  set(elf ${CMAKE_CURRENT_BINARY_DIR}/cortex_m3/mcu_firmware.elf)
  add_custom_command(OUTPUT ${elf}
    COMMAND ${MORPHNAV_ARM_GXX} -mcpu=cortex-m3 -mthumb -nostdlib -nostartfiles -static
            ${arm_objects} -o ${elf}
    DEPENDS ${arm_objects} COMMENT "Cortex-M3: linking the firmware freestanding" VERBATIM)
  add_custom_target(mcu_firmware_cortex_m3 ALL DEPENDS ${elf})
else()
  message(STATUS "arm-none-eabi-g++ not found: skipping the Cortex-M3 firmware build check")
endif()
