# The sanitizer build (HELI_SANITIZE=ON, scripts/sanitize.sh): AddressSanitizer, its leak
# checker and UndefinedBehaviorSanitizer on every target of the project, for the test
# suite and the libFuzzer targets in fuzz/ (HELI_FUZZ=ON, clang only).  One build serves
# both: with HELI_FUZZ the project's code also carries libFuzzer's coverage
# instrumentation (-fsanitize=fuzzer-no-link), which costs the tests little.
option(HELI_SANITIZE "Build with -fsanitize=address,undefined (the sanitizer build, scripts/sanitize.sh)" OFF)
option(HELI_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang and HELI_SANITIZE)" OFF)

if(HELI_FUZZ AND NOT (HELI_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  message(FATAL_ERROR "HELI_FUZZ=ON needs clang++ and HELI_SANITIZE=ON (scripts/sanitize.sh configures both)")
endif()

if(HELI_SANITIZE)
  # -O1 and line tables only: readable reports at a fraction of the compile time of -O2 -g
  # (docs/testing.md).  Asserts stay on (no NDEBUG): Eigen's
  # bounds checks are findings too.
  add_compile_options(-O1 -gline-tables-only -fno-omit-frame-pointer
                      -fsanitize=address,undefined -fno-sanitize-recover=undefined
                      # The vptr check reads a polymorphic class's typeinfo, which the flight
                      # library (compiled -fno-rtti, flight/CMakeLists.txt) does not emit: every
                      # program linking it would fail to link.
                      -fno-sanitize=vptr)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
  # Eigen turns its own aligned allocator on under GCC's -fsanitize=address
  # (__SANITIZE_ADDRESS__, Eigen/src/Core/util/Memory.h): memory that the system's
  # Ceres (built without it) allocates would then be freed by the handmade free, and
  # the other way round.  Pin the value the system's libraries were built with.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  if(HELI_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

# Targets whose own code is thin (test bodies, the command line's argument handling and
# output) are compiled at -O0 in the sanitizer build: half the compile time of -O1
# (tests/estimation/ins_ekf_test.cc 24 s instead of 49 s, docs/testing.md); the libraries they call
# keep -O1.  No effect in other builds.
function(heli_sanitize_fast_compile target)
  if(HELI_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()
