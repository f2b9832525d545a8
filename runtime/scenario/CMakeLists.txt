# Scenario files (docs/scenarios.md), controller gains and the controller registry: the
# ground side that fills the plain option structs of the layers above.
heli_add_library(scenario
  SOURCES backstepping_gains.cc controller_registry.cc scenario.cc scenario_options.cc sensor_files.cc
          simulation_summary.cc replay.cc
  PUBLIC heli_simulation heli_io
  PRIVATE yaml-cpp)
