# The helicopter model: parameter sets and their files, the inflow solve, the plant model
# with its total Jacobians, trim and linear modes, and their reports (JSON).
heli_add_library(model
  SOURCES linear_modes.cc model_report.cc parameter_set.cc plant_model.cc trim.cc
  PUBLIC heli_common nlohmann_json::nlohmann_json
  PRIVATE heli_io yaml-cpp)
