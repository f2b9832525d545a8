# The flight library (docs/flight.md): the controllers and the estimator as they run on a
# flight computer - the PID, the adaptive backstepping controller with its mass
# estimators, the controller step, the rotor-state observer and the INS/GNSS EKF with its
# output stage - templated on Scalar (double and float instantiated here), on the
# generated functions and Eigen only.  Its rules, each held by the build or a test:
#   * compiled with -fno-exceptions -fno-rtti (this target: the build is the check);
#   * no heap allocation after initialisation (tests/flight/flight_allocation_test.cc);
#   * no iostream, filesystem, YAML, threads or runtime/ headers (tests/flight/flight_rules_test.sh);
#   * fixed-size storage, errors as status codes and health flags; deterministic.
add_library(heli_flight STATIC
  control/backstepping.cc control/controller_step.cc control/mass_estimator.cc control/pid.cc
  estimation/ins_ekf.cc estimation/rotor_state_observer.cc estimation/state_estimator.cc
  status.cc)
add_library(heli::flight ALIAS heli_flight)
set_target_properties(heli_flight PROPERTIES EXPORT_NAME flight)
target_link_libraries(heli_flight PUBLIC heli_generated)
target_compile_options(heli_flight PRIVATE -fno-exceptions -fno-rtti)
heli_warnings(heli_flight)
set_property(GLOBAL APPEND PROPERTY HELI_EXPORTED_LIBRARIES heli_flight)
# GCC 12 reports a false -Warray-bounds in Eigen's SSE path for products into 2-vectors of
# float (the packet branch it analyses is not taken for 2 floats; Eigen issue 2506).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(control/backstepping.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
endif()
