# The flight library's C interface for autopilots (heli_flight.h, docs/flight.md "C
# interface"): the adapter over the library, compiled as the library is (-fno-exceptions
# -fno-rtti), and the swashplate mixer in C99.  The firmware build (firmware/) compiles the
# same files for the microcontroller.
add_library(heli_flight_c STATIC heli_flight.cc heli_flight_swashplate.c)
add_library(heli::flight_c ALIAS heli_flight_c)
set_target_properties(heli_flight_c PROPERTIES EXPORT_NAME flight_c)
target_link_libraries(heli_flight_c PUBLIC heli_flight)
set_target_properties(heli_flight_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(heli_flight_c PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
heli_warnings(heli_flight_c)
if(UNIX)
  target_link_libraries(heli_flight_c PUBLIC m)  # the mixer's cos and sin, for C callers
endif()
set_property(GLOBAL APPEND PROPERTY HELI_EXPORTED_LIBRARIES heli_flight_c)
