# Estimation and sensing: the sensor models, the INS/GNSS EKF, the rotor-state observer
# and the estimation loop that feeds the controller.  No YAML, no scenario.
heli_add_library(estimation
  SOURCES ins_ekf.cc sensor_options.cc sensors.cc state_estimation.cc
  PUBLIC heli_model heli_control)
