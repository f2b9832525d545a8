# Identification of rotor and flapping parameters from logged flights: log input (CSV,
# MATLAB .mat through libmatio) with mapping files, the data-compatibility check,
# output-error fits in Ceres with analytic or automatic-differentiation sensitivities,
# uncertainties, reports.
find_package(ZLIB REQUIRED)  # compressed MAT variables inflated to check their layout (mat_layout.h)
add_library(heli_identification
  compatibility_check.cc
  fit_data.cc
  fit_report.cc
  frequency_domain_fit.cc
  frequency_fit_report.cc
  flight_log_reader.cc
  frequency_response.cc
  ident_model.cc
  identify.cc
  input_interpolation.cc
  linear_model_response.cc
  log_mapping.cc
  mat_file.cc
  mat_layout.cc
  output_error.cc
  segment_costs.cc
  segment_simulator.cc
  signals.cc
  spectral_estimation.cc
  structure_probe.cc
  types.cc
  uncertainty.cc
  uniform_log.cc
  ulog_file.cc
  ulog_flight_log.cc
  units.cc)
add_library(heli::identification ALIAS heli_identification)
set_target_properties(heli_identification PROPERTIES EXPORT_NAME identification)
target_link_libraries(heli_identification
  PUBLIC heli_runtime Ceres::ceres nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::MATIO ZLIB::ZLIB Threads::Threads yaml-cpp)
heli_warnings(heli_identification)
