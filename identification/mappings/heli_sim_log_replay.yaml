# Log mapping for `heli replay` of `heli sim --log` logs of a flight with sensors: the
# samples as the estimator received them (each sensor's columns hold its latest sample,
# NaN before the first: `held`), the GNSS fix with its time of validity.  The simulator
# logs at its control samples, so the rows are the replay's control samples.
name: heli_sim_log_replay
description: >-
  Simulator logs of this project with sensors on: IMU, GNSS (with time of validity), baro
  and heading samples as delivered to the estimator.
format: csv
time: {column: time, unit: s}
signals:
  roll_rate:     {column: gyro_x, unit: "rad/s", held: true}
  pitch_rate:    {column: gyro_y, unit: "rad/s", held: true}
  yaw_rate:      {column: gyro_z, unit: "rad/s", held: true}
  accel_x:       {column: accel_x, unit: "m/s^2", held: true}
  accel_y:       {column: accel_y, unit: "m/s^2", held: true}
  accel_z:       {column: accel_z, unit: "m/s^2", held: true}
  gnss_north:    {column: gnss_north, unit: "m", held: true, optional: true}
  gnss_east:     {column: gnss_east, unit: "m", held: true, optional: true}
  gnss_down:     {column: gnss_down, unit: "m", held: true, optional: true}
  gnss_v_north:  {column: gnss_v_north, unit: "m/s", held: true, optional: true}
  gnss_v_east:   {column: gnss_v_east, unit: "m/s", held: true, optional: true}
  gnss_v_down:   {column: gnss_v_down, unit: "m/s", held: true, optional: true}
  gnss_time:     {column: gnss_time, unit: "s", held: true, optional: true}
  baro_altitude: {column: baro_altitude, unit: "m", held: true, optional: true}
  heading:       {column: heading, unit: "rad", held: true, optional: true}
