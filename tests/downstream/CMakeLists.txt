# A project outside this repository that uses the installed heli package, as a user's
# would: find_package(heli) and the namespaced targets.  Built by tests/downstream_test.sh.
cmake_minimum_required(VERSION 3.20)
project(heli_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(heli 0.2 REQUIRED)

add_executable(hover_check hover_check.cc)
target_link_libraries(hover_check PRIVATE heli::control heli::estimation heli::scenario heli::campaign
  heli::identification)

# Every installed header compiles, and together (none includes a header that was not
# installed): one translation unit of them all, listed by tests/downstream_test.sh.
if(HELI_INSTALLED_HEADERS)
  set(unit ${CMAKE_CURRENT_BINARY_DIR}/installed_headers.cc)
  set(text "")
  foreach(header ${HELI_INSTALLED_HEADERS})
    string(APPEND text "#include \"${header}\"\n")
  endforeach()
  file(WRITE ${unit} "${text}")
  add_library(installed_headers OBJECT ${unit})
  target_link_libraries(installed_headers PRIVATE heli::runtime heli::identification)
endif()
