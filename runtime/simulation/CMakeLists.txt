# The simulated world and the loop: the closed-loop simulator, actuators, wind, reference
# trajectories (analytic, splines, CSV samples), excitation, oscillation figures, flight logs.
heli_add_library(simulation
  SOURCES actuators.cc excitation.cc flight_log_writer.cc minimum_snap_spline.cc option_tables.cc oscillation.cc
          reference_files.cc reference_trajectory.cc sampled_reference.cc simulator.cc wind_field.cc
  PUBLIC heli_model heli_control heli_estimation
  PRIVATE heli_io yaml-cpp PkgConfig::FFTW3)
