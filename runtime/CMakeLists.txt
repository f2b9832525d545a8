# The runtime library: parameter sets, inflow solve, total Jacobians, trim, modes,
# references (analytic, waypoint splines, CSV samples), actuators, wind, the closed-loop simulator, the PID and adaptive backstepping
# controllers, scenario files and flight logs.
add_library(heli_runtime
  actuators.cc
  atomic_file.cc
  backstepping_controller.cc
  controller_registry.cc
  controller_tuning.cc
  controller_types.cc
  csv_table.cc
  data_directory.cc
  derivative_study.cc
  flight_log_writer.cc
  ins_ekf.cc
  linear_modes.cc
  mass_estimator.cc
  minimum_snap_spline.cc
  nelder_mead.cc
  parallel_for.cc
  parameter_set.cc
  pid_controller.cc
  plant_model.cc
  reference_trajectory.cc
  rotor_state_observer.cc
  sampled_reference.cc
  scenario.cc
  sensors.cc
  state_estimation.cc
  simulator.cc
  text.cc
  trim.cc
  wind_field.cc
  yaml_input.cc)
add_library(heli::runtime ALIAS heli_runtime)
set_target_properties(heli_runtime PROPERTIES EXPORT_NAME runtime)
target_link_libraries(heli_runtime
  PUBLIC heli_generated Eigen3::Eigen
  PRIVATE yaml-cpp Threads::Threads)
heli_warnings(heli_runtime)
target_compile_definitions(heli_runtime PRIVATE
  HELI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
  HELI_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/heli")
