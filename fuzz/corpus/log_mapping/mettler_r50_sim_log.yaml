# Log mapping for simulated logs of the Mettler R-50 hover model (model mettler_r50), as the
# identification tests write them: perturbation states under their model names with SI units
# in the header.  Only what a real helicopter's sensors measure is read: body velocities,
# rates, roll and pitch, and the inputs; the flapping, stabilizer-bar and yaw-damper states
# are left to the fit as unmeasured states.
name: mettler_r50_sim_log
description: >-
  Simulated Mettler R-50 hover logs, sensor signals only.
format: csv
time: {column: time, unit: s}
# The tests' simulated flights feed the model the cubic spline through the input samples.
input_interpolation: cubic
signals:
  u_body:     {column: u_body, unit: "m/s"}
  v_body:     {column: v_body, unit: "m/s"}
  w_body:     {column: w_body, unit: "m/s"}
  roll_rate:  {column: roll_rate, unit: "rad/s"}
  pitch_rate: {column: pitch_rate, unit: "rad/s"}
  yaw_rate:   {column: yaw_rate, unit: "rad/s"}
  roll:       {column: roll, unit: "rad"}
  pitch:      {column: pitch, unit: "rad"}
  delta_lat:  {column: delta_lat, unit: "1"}
  delta_lon:  {column: delta_lon, unit: "1"}
  delta_col:  {column: delta_col, unit: "1"}
  delta_ped:  {column: delta_ped, unit: "1"}
ignore: [flap_lon, flap_lat, yaw_rate_feedback, flybar_lon, flybar_lat]
