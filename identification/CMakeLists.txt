# Identification of rotor and flapping parameters from logged flights (issue 5): log
# input (CSV, MATLAB .mat through libmatio) with mapping files, the data-compatibility
# check, output-error fits in Ceres with analytic or automatic-differentiation
# sensitivities, uncertainties, reports; and the `heli check-log` / `heli identify`
# subcommands.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
set(HELI_REPORT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib that draws identification reports")

add_library(heli_identification
  heli/ident/compatibility_check.cc
  heli/ident/fit_report.cc
  heli/ident/flight_log.cc
  heli/ident/ident_model.cc
  heli/ident/identify.cc
  heli/ident/log_mapping.cc
  heli/ident/mat_file.cc
  heli/ident/output_error.cc
  heli/ident/segment_simulator.cc
  heli/ident/signals.cc
  heli/ident/text.cc
  heli/ident/uncertainty.cc
  heli/ident/uniform_log.cc
  heli/ident/units.cc)
target_include_directories(heli_identification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(heli_identification
  PUBLIC heli_runtime Ceres::ceres nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::MATIO Threads::Threads heli_warnings)
target_compile_definitions(heli_identification PRIVATE
  HELI_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report/plot_fit.py"
  HELI_REPORT_PYTHON="${HELI_REPORT_PYTHON}")

# The subcommands join the `heli` executable of runtime/.
target_sources(heli PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_log_command.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_support.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/identify_command.cc)
target_link_libraries(heli PRIVATE heli_identification)
