# Ideal sensors for the kinematics model (model kinematics): unit scale factors, zero
# biases.  The start point of `heli check-log`, which estimates how far a log is from it.
name: kinematics_ideal_sensors
model: kinematics
description: >-
  Ideal rate gyros and accelerometers (scale 1, bias 0) and standard gravity.
parameters:
  roll_rate_scale:  {value: 1.0, unit: "1", source: "ideal sensor: unit scale factor"}
  roll_rate_bias:   {value: 0.0, unit: "rad/s", source: "ideal sensor: no bias"}
  pitch_rate_scale: {value: 1.0, unit: "1", source: "ideal sensor: unit scale factor"}
  pitch_rate_bias:  {value: 0.0, unit: "rad/s", source: "ideal sensor: no bias"}
  yaw_rate_scale:   {value: 1.0, unit: "1", source: "ideal sensor: unit scale factor"}
  yaw_rate_bias:    {value: 0.0, unit: "rad/s", source: "ideal sensor: no bias"}
  accel_x_scale:    {value: 1.0, unit: "1", source: "ideal sensor: unit scale factor"}
  accel_x_bias:     {value: 0.0, unit: "m/s^2", source: "ideal sensor: no bias"}
  accel_y_scale:    {value: 1.0, unit: "1", source: "ideal sensor: unit scale factor"}
  accel_y_bias:     {value: 0.0, unit: "m/s^2", source: "ideal sensor: no bias"}
  accel_z_scale:    {value: 1.0, unit: "1", source: "ideal sensor: unit scale factor"}
  accel_z_bias:     {value: 0.0, unit: "m/s^2", source: "ideal sensor: no bias"}
  gravity:          {value: 9.80665, unit: "m/s^2", source: "standard gravity (CGPM 1901)"}
