# A project outside this repository that uses the installed heli package, as a user's
# would: find_package(heli) and the namespaced targets.  Built by tests/downstream_test.sh.
cmake_minimum_required(VERSION 3.20)
project(heli_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(heli 0.2 REQUIRED)

add_executable(hover_check hover_check.cc)
target_link_libraries(hover_check PRIVATE heli::runtime heli::identification)
