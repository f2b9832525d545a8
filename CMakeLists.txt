# Open toolchain for designing, checking and identifying nonlinear flight controllers of
# small unmanned helicopters.  Layers (docs/architecture.md):
#   derivation/ (SymPy) -> generated/ (committed C++) -> runtime/ (model, simulator,
#   controllers) -> identification/ (Ceres) -> apps/heli/ (the `heli` command line);
#   tests/ (GoogleTest via CTest) and bench/ (Google Benchmark).
# The repository's top directory is the one include root: every project header is
# included by its path from there ("runtime/simulation/simulator.h", "generated/helicopter/dynamics.h").
cmake_minimum_required(VERSION 3.20)
project(heli VERSION 0.2.0 LANGUAGES C CXX)  # C: the C interface and its test

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(HELI_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" ON)
option(HELI_BUILD_BENCHMARKS "Build the Google Benchmark binary heli_bench" ON)
option(HELI_WARNINGS_AS_ERRORS "Treat compiler warnings in the project's own code as errors" OFF)

# The derivation must run with Debian's SymPy (python3-sympy 1.11.1): the python3 first
# on PATH may be another interpreter with another SymPy, which prints other code.
set(HELI_DERIVATION_PYTHON /usr/bin/python3 CACHE FILEPATH "Python that runs derivation/")
# Python with matplotlib that draws figures (identification reports, flight plots).
set(HELI_PLOT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib that draws figures")

include(cmake/HeliSanitize.cmake)

# The Python module `heli` (python/, docs/python.md): pybind11 bindings of the libraries, on by
# default where Debian's pybind11 is found, built for Debian's Python (never another python3
# first on PATH: numpy and pytest are Debian's).
set(HELI_PYTHON /usr/bin/python3 CACHE FILEPATH "Python the module heli is built for, tested and run with")
set(Python_EXECUTABLE ${HELI_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
option(HELI_BUILD_PYTHON "Build the Python module heli (pybind11, python/)" ${pybind11_FOUND})
if(HELI_BUILD_PYTHON)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  # The static libraries are linked into the module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)  # the oscillation figures' real FFTs

# Warnings for the project's own targets (dependencies come in as system headers).
function(heli_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra $<$<BOOL:${HELI_WARNINGS_AS_ERRORS}>:-Werror>)
endfunction()

# The committed generated code: headers templated on Scalar (any Scalar, ceres::Jet too),
# and the double instantiation of every generated function, compiled once here: the
# headers declare it `extern`, so that their users do not compile it again.
# generated/sources.cmake (written by the generator) lists the translation units.
include(generated/sources.cmake)
list(TRANSFORM HELI_GENERATED_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/generated/)
add_library(heli_generated STATIC ${HELI_GENERATED_SOURCES})
add_library(heli::generated ALIAS heli_generated)
set_target_properties(heli_generated PROPERTIES EXPORT_NAME generated)
target_include_directories(heli_generated PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/heli>)
target_link_libraries(heli_generated PUBLIC Eigen3::Eigen)
heli_warnings(heli_generated)
if(HELI_SANITIZE)
  # Fixed-size double arithmetic without input-dependent sizes: AddressSanitizer only.
  # UndefinedBehaviorSanitizer doubled the compile time of the largest unit
  # (dynamics_jacobians_no_cse.cc, clang 14 -O1: 59 s with it, 33 s without; docs/testing.md).
  target_compile_options(heli_generated PRIVATE -fno-sanitize=undefined)
  # The no-CSE variant serves only a test's comparison and the benchmarks: -O0, 12 s.
  set_source_files_properties(generated/helicopter/dynamics_jacobians_no_cse.cc PROPERTIES COMPILE_OPTIONS -O0)
endif()

if(HELI_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(derivation)
add_subdirectory(flight)
add_subdirectory(flight/c_api)
add_subdirectory(runtime)
add_subdirectory(identification)
add_subdirectory(apps/heli)
# The C interface's trace replay on the host and, cross-compiled, on a Cortex-M7 under QEMU.
add_subdirectory(firmware)
# heli_skipped_test(NAME REASON): a CTest test that says why it cannot run and is counted as
# skipped, not passed or failed (a part of the suite whose prerequisites are missing).
function(heli_skipped_test name reason)
  add_test(NAME ${name} COMMAND sh -c "echo '${reason}'; exit 77")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()
if(HELI_BUILD_PYTHON)
  add_subdirectory(python)
elseif(HELI_BUILD_TESTS)
  foreach(part model simulation identification campaign examples)
    heli_skipped_test(python_${part} "python_${part} skipped: the Python module is not built (HELI_BUILD_PYTHON=OFF, the default without pybind11: apt-get install pybind11-dev python3-pybind11)")
  endforeach()
endif()
if(HELI_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HELI_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# Fuzz targets of the input readers (fuzz/README.md): libFuzzer binaries in the sanitizer
# build, and in every build a replay of their corpora and regression inputs under CTest.
if(HELI_BUILD_TESTS OR HELI_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/HeliInstall.cmake)
