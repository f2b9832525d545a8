# Fuzz targets of the input readers (README.md here).  Each <target>_fuzz.cc defines
# LLVMFuzzerTestOneInput; it is built
#   * as a libFuzzer binary bin/<target>_fuzz in the sanitizer build with HELI_FUZZ=ON
#     (scripts/sanitize.sh runs each for a bounded time), and
#   * in every build with tests, with replay_main.cc as bin/<target>_fuzz_replay: CTest's
#     fuzz_replay_<target> runs the seed corpus fuzz/corpus/<target>/ and the inputs that
#     once were findings, tests/fuzz_regressions/<target>/, through it.
set(HELI_FUZZ_TARGETS parameter_set scenario gains log_mapping csv_log mat_log ulog campaign campaign_manifest
    frequency_response excitation sensors actuators)
set(HELI_FUZZ_RUNTIME_ONLY parameter_set scenario gains campaign campaign_manifest excitation sensors actuators)

add_library(heli_fuzz_input STATIC fuzz_input.cc)
target_link_libraries(heli_fuzz_input PUBLIC heli_runtime)
target_compile_definitions(heli_fuzz_input PRIVATE HELI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
heli_warnings(heli_fuzz_input)

foreach(target ${HELI_FUZZ_TARGETS})
  set(libraries heli_fuzz_input heli_runtime)
  if(NOT target IN_LIST HELI_FUZZ_RUNTIME_ONLY)
    list(APPEND libraries heli_identification)
  endif()
  if(HELI_FUZZ)
    add_executable(${target}_fuzz ${target}_fuzz.cc)
    target_link_libraries(${target}_fuzz PRIVATE ${libraries})
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    heli_warnings(${target}_fuzz)
  endif()
  if(HELI_BUILD_TESTS)
    add_executable(${target}_fuzz_replay ${target}_fuzz.cc replay_main.cc)
    target_link_libraries(${target}_fuzz_replay PRIVATE ${libraries})
    heli_warnings(${target}_fuzz_replay)
    heli_sanitize_fast_compile(${target}_fuzz_replay)
    add_test(NAME fuzz_replay_${target}
      COMMAND ${target}_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
              ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/${target})
    set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()
