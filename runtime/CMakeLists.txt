# The runtime library: parameter sets, inflow solve, total Jacobians, trim, modes,
# references (analytic, waypoint splines, CSV samples), actuators, wind, the closed-loop simulator, the PID and adaptive backstepping
# controllers, scenario files and flight logs.
add_library(heli_runtime
  actuators.cc
  atomic_file.cc
  command_outputs.cc
  backstepping_controller.cc
  controller_registry.cc
  controller_tuning.cc
  controller_types.cc
  csv_table.cc
  data_directory.cc
  derivative_study.cc
  excitation.cc
  flight_log_writer.cc
  input_file.cc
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

# Monte Carlo campaigns and parameter sweeps (docs/campaigns.md): specification, sampling,
# statistics, the runs on threads, the results directory.
add_library(heli_campaign
  campaign.cc
  campaign_metrics.cc
  campaign_results.cc
  campaign_sampling.cc
  campaign_spec.cc
  campaign_statistics.cc)
target_link_libraries(heli_campaign PUBLIC heli_runtime PRIVATE yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
heli_warnings(heli_campaign)

# The same campaigns over the processes of an MPI job: optional, on when CMake finds MPI
# (Debian: libopenmpi-dev); HELI_WITH_MPI=OFF leaves it out.
option(HELI_WITH_MPI "Build heli campaign's MPI distribution when MPI is found" ON)
if(HELI_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  add_library(heli_campaign_mpi campaign_mpi.cc)
  target_link_libraries(heli_campaign_mpi PUBLIC heli_campaign PRIVATE MPI::MPI_CXX)
  target_compile_definitions(heli_campaign_mpi PUBLIC HELI_HAVE_MPI=1)
  heli_warnings(heli_campaign_mpi)
  message(STATUS "heli campaign: MPI found (${MPIEXEC_EXECUTABLE}), heli campaign runs under mpirun")
else()
  message(STATUS "heli campaign: MPI not found; heli campaign runs on threads only")
endif()
