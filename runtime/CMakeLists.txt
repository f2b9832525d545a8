# Model library (parameter sets, inflow, total Jacobians, trim, modes) and the `heli`
# command-line tool.
add_library(heli_runtime
  heli/atomic_file.cc
  heli/backstepping_controller.cc
  heli/controller_registry.cc
  heli/derivative_study.cc
  heli/flight_log.cc
  heli/nelder_mead.cc
  heli/pid_controller.cc
  heli/pid_tuning.cc
  heli/reference_trajectory.cc
  heli/scenario.cc
  heli/simulator.cc
  heli/text.cc
  heli/wind_field.cc
  heli/csv_table.cc
  heli/linear_modes.cc
  heli/parameter_set.cc
  heli/plant_model.cc
  heli/trim.cc
  heli/yaml_input.cc)
target_include_directories(heli_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(heli_runtime
  PUBLIC heli_generated Eigen3::Eigen Ceres::ceres yaml-cpp
  PRIVATE heli_warnings)
target_compile_definitions(heli_runtime PRIVATE HELI_PARAMS_DIR="${PROJECT_SOURCE_DIR}/params")

add_executable(heli
  cli/derivatives_command.cc
  cli/gust_sweep_command.cc
  cli/heli_main.cc
  cli/model_info_command.cc
  cli/sim_command.cc
  cli/simulation_json.cc
  cli/trim_command.cc
  cli/tune_pid_command.cc)
target_link_libraries(heli PRIVATE heli_runtime CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads heli_warnings)
