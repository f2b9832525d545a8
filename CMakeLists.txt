# Open toolchain for designing, checking and identifying nonlinear flight controllers of
# small unmanned helicopters.  Layout: derivation/ (SymPy) -> generated/ (committed C++)
# -> runtime/ (model, simulator, controllers, `heli` CLI) -> identification/ (Ceres);
# tests/ (GoogleTest via CTest) and bench/ (Google Benchmark).
cmake_minimum_required(VERSION 3.20)
project(heli VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The derivation must run with Debian's SymPy (python3-sympy 1.11.1): the python3 first
# on PATH may be another interpreter with another SymPy, which prints other code.
set(HELI_DERIVATION_PYTHON /usr/bin/python3 CACHE FILEPATH "Python that runs derivation/")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

# Warnings for the project's own targets (dependencies come in as system headers).
add_library(heli_warnings INTERFACE)
target_compile_options(heli_warnings INTERFACE -Wall -Wextra)

# The committed generated code: header-only, templated on Scalar.
add_library(heli_generated INTERFACE)
target_include_directories(heli_generated INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/generated)
target_link_libraries(heli_generated INTERFACE Eigen3::Eigen)

enable_testing()

add_subdirectory(derivation)
add_subdirectory(runtime)
add_subdirectory(identification)
add_subdirectory(tests)
add_subdirectory(bench)
