# The firmware image (docs/flight.md "The firmware image"): the flight library, its C
# interface and the trace replay cross-compiled for a Cortex-M7 with hard floating point,
# linked for QEMU's mps2-an500 with its own start-up (firmware/mcu/).  Configured by the
# main build as an ExternalProject (firmware/CMakeLists.txt) with
# cmake/toolchains/arm-cortex-m7.cmake; on its own:
#   cmake -S firmware/cross -B build-fw -G Ninja \
#     -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-cortex-m7.cmake \
#     -DHELI_SOURCE_DIR=$PWD -DHELI_TRACE_SOURCE=build/firmware/heli_trace.c
cmake_minimum_required(VERSION 3.20)
project(heli_firmware LANGUAGES C CXX)

set(HELI_SOURCE_DIR "" CACHE PATH "The repository's top directory")
set(HELI_TRACE_SOURCE "" CACHE FILEPATH "The generated trace (heli_trace_generator's C file)")
set(HELI_EIGEN_INCLUDE_DIR /usr/include/eigen3 CACHE PATH "Eigen's headers")
set(HELI_FIRMWARE_OPTIMIZATION -O2 CACHE STRING "Optimisation of the image: -O2 or -Os")
set(HELI_FIRMWARE_STACK_BYTES 16384 CACHE STRING "Stack reserved in RAM [bytes]")
if(NOT HELI_SOURCE_DIR OR NOT HELI_TRACE_SOURCE)
  message(FATAL_ERROR "firmware: set HELI_SOURCE_DIR and HELI_TRACE_SOURCE")
endif()
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The flight library's sources, as flight/CMakeLists.txt lists them for heli_flight.
file(READ ${HELI_SOURCE_DIR}/flight/CMakeLists.txt flight_cmake)
string(REGEX MATCH "add_library\\(heli_flight STATIC([^)]*)\\)" _ "${flight_cmake}")
string(REGEX REPLACE "[ \t\r\n]+" ";" flight_sources "${CMAKE_MATCH_1}")
list(FILTER flight_sources INCLUDE REGEX "\\.cc$")
list(TRANSFORM flight_sources PREPEND ${HELI_SOURCE_DIR}/flight/)

set(mcu ${HELI_SOURCE_DIR}/firmware/mcu)
add_executable(heli_firmware
  ${flight_sources}
  ${HELI_SOURCE_DIR}/flight/c_api/heli_flight.cc
  ${HELI_SOURCE_DIR}/flight/c_api/heli_flight_swashplate.c
  ${HELI_SOURCE_DIR}/firmware/replay/heli_replay.c
  ${HELI_TRACE_SOURCE}
  ${mcu}/startup.c ${mcu}/main.c ${mcu}/platform_mcu.c ${mcu}/semihosting.c ${mcu}/no_heap.c ${mcu}/cxx_runtime.cc)
set_target_properties(heli_firmware PROPERTIES SUFFIX .elf)
target_include_directories(heli_firmware PRIVATE ${HELI_SOURCE_DIR})
target_include_directories(heli_firmware SYSTEM PRIVATE ${HELI_EIGEN_INCLUDE_DIR})
# Bitwise comparable with the host's replay (firmware/CMakeLists.txt heli_replay_host): no
# contraction into fused multiply-adds, errno-free math (sqrtf in one instruction), and
# no vectorisation (there is none on the M7).  -Wdouble-promotion names every place where
# float code computes in double (emulated in software on an fpv5-sp-d16 FPU).
target_compile_definitions(heli_firmware PRIVATE NDEBUG HELI_FLIGHT_NO_HEAP HELI_FLIGHT_FLOAT_ONLY)
# A sampling profiler in place of the clock (firmware/profile.sh); not for the tests.
option(HELI_FIRMWARE_PROFILE "Print the PC every 97 SysTick ticks instead of timing" OFF)
if(HELI_FIRMWARE_PROFILE)
  target_compile_definitions(heli_firmware PRIVATE HELI_FIRMWARE_PROFILE)
endif()
target_compile_options(heli_firmware PRIVATE
  ${HELI_FIRMWARE_OPTIMIZATION} -ffunction-sections -fdata-sections -ffp-contract=off -fno-math-errno
  -Wall -Wextra -Wdouble-promotion
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit>)
# GCC 12's false -Warray-bounds in Eigen (flight/CMakeLists.txt).
set_source_files_properties(${HELI_SOURCE_DIR}/flight/control/backstepping.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
target_link_options(heli_firmware PRIVATE
  -nostartfiles -T ${mcu}/mps2_an500.ld -Wl,--defsym=__stack_size__=${HELI_FIRMWARE_STACK_BYTES}
  -Wl,--gc-sections -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/heli_firmware.map -Wl,--print-memory-usage)
set_property(TARGET heli_firmware APPEND PROPERTY LINK_DEPENDS ${mcu}/mps2_an500.ld)
find_program(HELI_ARM_SIZE arm-none-eabi-size REQUIRED)
add_custom_command(TARGET heli_firmware POST_BUILD COMMAND ${HELI_ARM_SIZE} $<TARGET_FILE:heli_firmware> VERBATIM)
