# GoogleTest suites, run through CTest.  Each test holds the code against an independent
# reference: automatic differentiation, central differences, the reference's sanity
# figures, or known-bad input.
find_package(GTest REQUIRED)
include(GoogleTest)

# Test binaries with tests of more than ~5 s in the release build (minutes under the
# sanitizers): label slow.  The sanitizer build (scripts/sanitize.sh) neither builds nor
# runs them (docs/testing.md).
set(HELI_SLOW_TESTS identification_trex550_test identification_whiteness_test identification_recovery_test
    identification_compatibility_test frozen_gains_goals_test)

# heli_add_test(FOLDER/NAME [libraries...]): the test binary NAME from FOLDER/NAME.cc.
function(heli_add_test path)
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.cc)
  target_link_libraries(${name} PRIVATE heli_runtime Ceres::ceres GTest::gtest_main nlohmann_json::nlohmann_json ${ARGN})
  heli_warnings(${name})
  heli_sanitize_fast_compile(${name})
  if(HELI_SANITIZE)
    # tests/support/sanitizer_build.h: the long flights and ensembles are shorter there, and
    # the allocation test counts operator new alone (the sanitizers own malloc).
    target_compile_definitions(${name} PRIVATE HELI_SANITIZE_BUILD)
  endif()
  set(properties TIMEOUT 900)
  if(name IN_LIST HELI_SLOW_TESTS)
    if(HELI_SANITIZE)
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
      return()
    endif()
    list(APPEND properties LABELS slow)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

heli_add_test(generated/generated_jacobians_test)
heli_add_test(generated/generated_tables_test)
heli_add_test(model/inflow_test)
heli_add_test(model/physics_test)
heli_add_test(model/parameter_set_test)
heli_add_test(io/io_test)
heli_add_test(io/input_limits_test)
heli_add_test(common/rk4_test)
heli_add_test(common/option_table_test heli_campaign)
heli_add_test(simulation/reference_trajectory_test)
heli_add_test(simulation/minimum_snap_spline_test)
heli_add_test(simulation/sampled_reference_test)
heli_add_test(simulation/actuators_test)
heli_add_test(simulation/wind_field_test)
heli_add_test(estimation/sensors_test)
heli_add_test(estimation/ins_ekf_test)
heli_add_test(simulation/simulator_test)
heli_add_test(estimation/rotor_state_observer_test)
heli_add_test(estimation/state_estimation_test)
heli_add_test(simulation/faults_test)
heli_add_test(scenario/scenario_test)
heli_add_test(scenario/cli_simulation_test)
heli_add_test(tuning/controller_tuning_test)
heli_add_test(tuning/robust_gains_test)
heli_add_test(tuning/frozen_gains_goals_test)
heli_add_test(control/backstepping_derivatives_test)
heli_add_test(control/backstepping_controller_test)
heli_add_test(control/disturbance_compensation_test)
heli_add_test(flight/backstepping_state_layout_test)
# The C interface from C (flight/c_api/heli_flight.h): a C99 program, not GoogleTest.
add_executable(heli_flight_c_api_test flight/heli_flight_c_api_test.c)
target_link_libraries(heli_flight_c_api_test PRIVATE heli_trace_data heli_flight_c)
set_target_properties(heli_flight_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
heli_warnings(heli_flight_c_api_test)
add_test(NAME heli_flight_c_api COMMAND heli_flight_c_api_test)
heli_add_test(control/mass_estimator_test)
heli_add_test(simulation/oscillation_test)
heli_add_test(simulation/excitation_test)
heli_add_test(flight/flight_allocation_test)
target_compile_definitions(parameter_set_test PRIVATE HELI_CLI_PATH="$<TARGET_FILE:heli>")
add_dependencies(parameter_set_test heli)

add_test(NAME readme_ci_command COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_ci_test.sh)

# Tests that read shipped files (scenarios/, params/) get the source tree's path.
foreach(test simulator_test rotor_state_observer_test state_estimation_test scenario_test cli_simulation_test controller_tuning_test robust_gains_test frozen_gains_goals_test backstepping_derivatives_test
        backstepping_controller_test disturbance_compensation_test mass_estimator_test oscillation_test generated_tables_test excitation_test
        flight_allocation_test faults_test)
  target_compile_definitions(${test} PRIVATE HELI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
foreach(test scenario_test cli_simulation_test controller_tuning_test)
  target_compile_definitions(${test} PRIVATE HELI_CLI_PATH="$<TARGET_FILE:heli>")
  add_dependencies(${test} heli)
endforeach()

add_test(NAME plot_flight COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_flight_test.sh $<TARGET_FILE:heli>)
set_tests_properties(plot_flight PROPERTIES TIMEOUT 300)

# Identification.  Real data are read from ../shared/data beside the project,
# never copied into it.
foreach(test identification_log_test identification_models_test identification_sensitivity_test
             identification_recovery_test identification_delay_test identification_mettler_test
             identification_trex550_test identification_compatibility_test identification_cli_test
             identification_types_test frequency_response_test identification_whiteness_test
             identification_validation_test identification_spectral_test identification_frequency_fit_test
             identification_ulog_test identification_sweep_test ceres_options_test replay_test)
  heli_add_test(identification/${test} heli_identification)
  target_compile_definitions(${test} PRIVATE
    HELI_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    HELI_MAPPINGS_DIR="${PROJECT_SOURCE_DIR}/identification/mappings")
endforeach()
# Writes MAT files of its own (a damaged compressed variable).
target_link_libraries(identification_log_test PRIVATE PkgConfig::MATIO)
# Flies the shipped scenarios with sensors to check a closed-loop log.
foreach(test identification_compatibility_test identification_sweep_test replay_test)
  target_compile_definitions(${test} PRIVATE HELI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
foreach(test identification_cli_test identification_spectral_test identification_frequency_fit_test
             identification_ulog_test identification_sweep_test replay_test)
  target_compile_definitions(${test} PRIVATE HELI_CLI_PATH="$<TARGET_FILE:heli>")
  add_dependencies(${test} heli)
endforeach()

add_test(NAME sim_log_identification
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/identification/sim_log_identification_test.sh $<TARGET_FILE:heli>)
set_tests_properties(sim_log_identification PROPERTIES TIMEOUT 300)

# The paper's scenarios with ideal sensors and actuators: logs pinned bit for bit.
add_test(NAME paper_logs_pinned COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_logs_test.sh $<TARGET_FILE:heli>)
set_tests_properties(paper_logs_pinned PROPERTIES TIMEOUT 300)

# `cmake --install` gives a package that a project outside this repository can use.
add_test(NAME downstream_project
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/downstream_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(downstream_project PROPERTIES LABELS install TIMEOUT 600)

# The flight library's include and allocation rules (tests/flight/flight_rules_test.sh).
add_test(NAME flight_rules COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flight/flight_rules_test.sh)

# The hand-written C++ follows .clang-format (tests/format_check.sh).
add_test(NAME format_hand_written COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh)

# Monte Carlo campaigns (docs/campaigns.md): the library, and `heli campaign` end to end
# (the same results on one thread, two, resumed, sharded and merged; bad input).
heli_add_test(campaign/campaign_test heli_campaign)
heli_add_test(campaign/campaign_cli_test heli_campaign)
target_compile_definitions(campaign_cli_test PRIVATE HELI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HELI_CLI_PATH="$<TARGET_FILE:heli>")
add_dependencies(campaign_cli_test heli)
# Under MPI (when built with it): mpirun -np 2 gives the single process's files, byte for byte.
if(TARGET heli_campaign_mpi AND MPIEXEC_EXECUTABLE)
  add_test(NAME campaign_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign/campaign_mpi_test.sh $<TARGET_FILE:heli>
    ${MPIEXEC_EXECUTABLE})
  set_tests_properties(campaign_mpi PROPERTIES TIMEOUT 300)
endif()
add_test(NAME plot_campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign/plot_campaign_test.sh $<TARGET_FILE:heli>)
set_tests_properties(plot_campaign PROPERTIES TIMEOUT 300)

# The docs' option tables are the declarations (runtime/common/option_table.h):
# `heli options --docs . --update` rewrites them.
add_test(NAME option_docs_up_to_date COMMAND heli options --docs ${PROJECT_SOURCE_DIR} --check)

# The layers of docs/architecture.md, one way; control and estimation free of YAML and
# scenarios, identification of the simulator, even transitively; folders of at most 25 files.
add_test(NAME architecture COMMAND ${HELI_DERIVATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/architecture_test.py
  ${PROJECT_SOURCE_DIR})
