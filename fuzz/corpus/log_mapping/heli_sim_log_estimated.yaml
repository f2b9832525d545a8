# Log mapping for `heli sim --log` flight logs of a run with sensors and the EKF
# (`estimator.type: ekf`, docs/estimator.md): what a real autopilot's log holds, as a PX4
# ULog does - the estimator's position, velocity and attitude (est_*), the raw gyro and
# accelerometer samples with their biases, noise and scale errors (gyro_*, accel_*), and
# the commands sent to the servos (delta_*_cmd, not the servo positions nobody logs).
# The true states, flapping and gyro integrator are left out.
name: heli_sim_log_estimated
description: >-
  Simulator logs with sensors: estimated states, raw IMU samples and commanded inputs.
format: csv
time: {column: time, unit: s}
# The simulator holds every command over its control step (zero-order hold).
input_interpolation: hold
signals:
  north:             {column: est_north, unit: "m"}
  east:              {column: est_east, unit: "m"}
  down:              {column: est_down, unit: "m"}
  v_north:           {column: est_v_north, unit: "m/s"}
  v_east:            {column: est_v_east, unit: "m/s"}
  v_down:            {column: est_v_down, unit: "m/s"}
  roll:              {column: est_roll, unit: "rad"}
  pitch:             {column: est_pitch, unit: "rad"}
  yaw:               {column: est_yaw, unit: "rad"}
  roll_rate:         {column: gyro_x, unit: "rad/s"}
  pitch_rate:        {column: gyro_y, unit: "rad/s"}
  yaw_rate:          {column: gyro_z, unit: "rad/s"}
  delta_lat:         {column: delta_lat_cmd, unit: "1"}
  delta_lon:         {column: delta_lon_cmd, unit: "1"}
  delta_col:         {column: delta_col_cmd, unit: "1"}
  delta_ped:         {column: delta_ped_cmd, unit: "1"}
  accel_x:           {column: accel_x, unit: "m/s^2"}
  accel_y:           {column: accel_y, unit: "m/s^2"}
  accel_z:           {column: accel_z, unit: "m/s^2"}
