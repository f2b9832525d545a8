# The controllers on the ground side: the flight library's PID and adaptive backstepping
# laws (flight/) behind the simulator's Controller interface, with their gains tables, log
# columns and derivative reports.  Plain option structs in, no YAML, no scenario.
heli_add_library(control
  SOURCES backstepping_controller.cc backstepping_gain_table.cc backstepping_reports.cc controller.cc
          controller_types.cc mass_estimator.cc pid_controller.cc
  PUBLIC heli_model heli_flight)
