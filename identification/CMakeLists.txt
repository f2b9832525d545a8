# Identification of rotor and flapping parameters from logged flights: log input (CSV,
# MATLAB .mat through libmatio) with mapping files, the data-compatibility check,
# output-error fits in Ceres with analytic or automatic-differentiation sensitivities,
# uncertainties, reports.
find_package(ZLIB REQUIRED)  # compressed MAT variables inflated to check their layout (mat_layout.h)
add_library(heli_identification
  logs/flight_log_reader.cc
  logs/input_interpolation.cc
  logs/log_mapping.cc
  logs/mat_file.cc
  logs/mat_layout.cc
  logs/signals.cc
  logs/ulog_file.cc
  logs/ulog_flight_log.cc
  logs/uniform_log.cc
  logs/units.cc
  time_domain/fit_data.cc
  time_domain/ident_model.cc
  time_domain/output_error.cc
  time_domain/output_error_setup.cc
  time_domain/segment_costs.cc
  time_domain/segment_simulator.cc
  time_domain/structure_probe.cc
  time_domain/uncertainty.cc
  compatibility/compatibility_check.cc
  frequency_domain/frequency_domain_fit.cc
  frequency_domain/frequency_response.cc
  frequency_domain/linear_model_response.cc
  frequency_domain/spectral_estimation.cc
  pipeline/frequency_pipeline.cc
  pipeline/identify.cc
  report/fit_report.cc
  report/frequency_fit_report.cc
  report/ulog_summary.cc
  ceres_options.cc
  types.cc)
add_library(heli::identification ALIAS heli_identification)
set_target_properties(heli_identification PROPERTIES EXPORT_NAME identification)
target_link_libraries(heli_identification
  PUBLIC heli_model heli_io Ceres::ceres nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::MATIO ZLIB::ZLIB Threads::Threads yaml-cpp)
heli_warnings(heli_identification)
