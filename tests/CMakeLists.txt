# GoogleTest suites, run through CTest.  Each test holds the code against an independent
# reference: automatic differentiation, central differences, the reference's sanity
# figures, or known-bad input.
include(GoogleTest)

function(heli_add_test name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE heli_runtime GTest::gtest_main heli_warnings ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

heli_add_test(generated_jacobians_test)
heli_add_test(inflow_test)
heli_add_test(physics_test)
heli_add_test(parameter_set_test)
heli_add_test(io_test)
heli_add_test(rk4_test)
target_compile_definitions(parameter_set_test PRIVATE HELI_CLI_PATH="$<TARGET_FILE:heli>")
add_dependencies(parameter_set_test heli)

add_test(NAME readme_ci_command COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_ci_test.sh)

# Identification (issue 5).  Real data are read from ../shared/data beside the project,
# never copied into it.
foreach(test identification_log_test identification_models_test identification_sensitivity_test
             identification_recovery_test identification_delay_test identification_mettler_test
             identification_trex550_test identification_compatibility_test identification_cli_test)
  heli_add_test(${test} heli_identification)
  target_compile_definitions(${test} PRIVATE
    HELI_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    HELI_MAPPINGS_DIR="${PROJECT_SOURCE_DIR}/identification/mappings")
endforeach()
target_compile_definitions(identification_cli_test PRIVATE HELI_CLI_PATH="$<TARGET_FILE:heli>")
add_dependencies(identification_cli_test heli)
