# The flight software on a microcontroller (docs/flight.md "The firmware image"):
#   heli_trace_generator  flies simulation_1_realistic at 400 Hz and writes the trace (C);
#   heli_trace_data       the trace as a library (the C interface's test replays it too);
#   heli_replay_host      the replay on the host: the flight library compiled again as the
#                         firmware compiles it (float, no vectorisation, no contraction);
#   heli_firmware_image   the Cortex-M7 image (firmware/cross/, an ExternalProject with
#                         cmake/toolchains/arm-cortex-m7.cmake), when arm-none-eabi-gcc and
#                         qemu-system-arm are found (HELI_FIRMWARE).
# Tests: firmware_trace_reproducible, firmware_qemu_replay (the image under QEMU against the
# host's replay), firmware_budgets (flash, RAM, heap).

add_executable(heli_trace_generator trace/trace_generator.cc)
target_link_libraries(heli_trace_generator PRIVATE heli_runtime heli_flight_c)
heli_warnings(heli_trace_generator)

# The recorded flight: 3 s of simulation_1_realistic's loop at a 400 Hz control rate (IMU
# 100 Hz, GNSS 5 Hz with 0.11 s latency, baro 50 Hz, heading 10 Hz), flown by the
# backstepping controller, the square's first leg starting at 0.5 s.
set(HELI_TRACE_SCENARIO ${PROJECT_SOURCE_DIR}/scenarios/simulation_1_realistic.yaml)
set(HELI_TRACE_ARGUMENTS --duration 3 --set simulation.control_period_s=0.0025 --set reference.start_s=0.5
    --set metrics.window_start_s=0 --set metrics.window_end_s=3
    --set controller.name=backstepping)
set(HELI_TRACE_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/heli_trace.c)
file(GLOB HELI_TRACE_INPUTS ${PROJECT_SOURCE_DIR}/scenarios/gains/*.yaml ${PROJECT_SOURCE_DIR}/params/*.yaml
     ${PROJECT_SOURCE_DIR}/params/*/*.yaml)
add_custom_command(OUTPUT ${HELI_TRACE_SOURCE}
  COMMAND heli_trace_generator ${HELI_TRACE_SCENARIO} ${HELI_TRACE_SOURCE} ${HELI_TRACE_ARGUMENTS}
  DEPENDS heli_trace_generator ${HELI_TRACE_SCENARIO} ${HELI_TRACE_INPUTS}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Recording the firmware's replay trace")
add_custom_target(heli_trace DEPENDS ${HELI_TRACE_SOURCE})
add_library(heli_trace_data STATIC ${HELI_TRACE_SOURCE})
target_link_libraries(heli_trace_data PUBLIC heli_flight_c)
set_target_properties(heli_trace_data PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)

find_program(HELI_ARM_GCC arm-none-eabi-gcc)
find_program(HELI_QEMU_ARM qemu-system-arm)
find_program(HELI_ARM_SIZE arm-none-eabi-size)
# The sanitizer build leaves it out: the image is not sanitized, and its comparison is with
# the release-style host replay.
if(HELI_ARM_GCC AND HELI_QEMU_ARM AND HELI_ARM_SIZE AND NOT HELI_SANITIZE)
  set(firmware_default ON)
else()
  set(firmware_default OFF)
endif()
option(HELI_FIRMWARE "Cross-compile the Cortex-M7 firmware image and test it under QEMU" ${firmware_default})
set(HELI_FIRMWARE_OPTIMIZATION -O2 CACHE STRING "Optimisation of the firmware image: -O2 or -Os")
set(HELI_FIRMWARE_FPU fpv5-d16 CACHE STRING "FPU of the firmware's Cortex-M7: fpv5-d16 or fpv5-sp-d16")

if(HELI_FIRMWARE)
  # The host's replay: the same sources as the image, compiled as the image compiles them.
  get_target_property(flight_sources heli_flight SOURCES)
  list(TRANSFORM flight_sources PREPEND ${PROJECT_SOURCE_DIR}/flight/)
  add_executable(heli_replay_host replay/heli_replay.c replay/platform_host.c ${flight_sources}
                 ${PROJECT_SOURCE_DIR}/flight/c_api/heli_flight.cc ${PROJECT_SOURCE_DIR}/flight/c_api/heli_flight_swashplate.c)
  target_link_libraries(heli_replay_host PRIVATE heli_trace_data heli_generated)
  set_target_properties(heli_replay_host PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
  target_compile_definitions(heli_replay_host PRIVATE NDEBUG EIGEN_DONT_VECTORIZE HELI_FLIGHT_NO_HEAP HELI_FLIGHT_FLOAT_ONLY)
  target_compile_options(heli_replay_host PRIVATE -O2 -ffp-contract=off -fno-math-errno
                         $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
  heli_warnings(heli_replay_host)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's false -Warray-bounds in Eigen (flight/CMakeLists.txt).
    set_source_files_properties(${PROJECT_SOURCE_DIR}/flight/control/backstepping.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
  endif()

  include(ExternalProject)
  set(firmware_dir ${CMAKE_CURRENT_BINARY_DIR}/cross)
  ExternalProject_Add(heli_firmware_image
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/cross
    BINARY_DIR ${firmware_dir}
    CMAKE_GENERATOR ${CMAKE_GENERATOR}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchains/arm-cortex-m7.cmake
               -DHELI_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DHELI_TRACE_SOURCE=${HELI_TRACE_SOURCE}
               -DHELI_EIGEN_INCLUDE_DIR=${EIGEN3_INCLUDE_DIR}
               -DHELI_FIRMWARE_OPTIMIZATION=${HELI_FIRMWARE_OPTIMIZATION} -DHELI_FIRMWARE_FPU=${HELI_FIRMWARE_FPU}
               -DCMAKE_C_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
               -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    DEPENDS heli_trace
    BUILD_BYPRODUCTS ${firmware_dir}/heli_firmware.elf)
endif()

if(HELI_BUILD_TESTS)
  add_test(NAME firmware_trace_reproducible
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trace/trace_reproducible_test.sh $<TARGET_FILE:heli_trace_generator>
                   ${HELI_TRACE_SOURCE} ${HELI_TRACE_SCENARIO} ${HELI_TRACE_ARGUMENTS}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(firmware_trace_reproducible PROPERTIES TIMEOUT 120)
  if(HELI_FIRMWARE)
    add_test(NAME firmware_qemu_replay
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware_test.sh replay ${HELI_QEMU_ARM}
                     ${firmware_dir}/heli_firmware.elf $<TARGET_FILE:heli_replay_host>)
    add_test(NAME firmware_budgets
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware_test.sh budgets ${HELI_ARM_SIZE}
                     ${firmware_dir}/heli_firmware.elf)
    set_tests_properties(firmware_qemu_replay firmware_budgets PROPERTIES TIMEOUT 300)
  else()
    # Skipped, and saying why (scripts/bootstrap.sh installs both).
    add_test(NAME firmware_qemu_replay
             COMMAND bash -c "echo 'skipped: HELI_FIRMWARE is OFF (arm-none-eabi-gcc or qemu-system-arm not found)'; exit 77")
    set_tests_properties(firmware_qemu_replay PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()
