# Log mapping for the flight logs of `heli sim --log` (docs/log-format.md): every column
# is named like the model variable it holds, with its SI unit in the header, in the
# project's axis conventions (FRD body axes, NED, Z-Y-X Euler angles).  Optional signals
# may be absent from a log.  Units given here must equal the header's.
name: heli_sim_log
description: >-
  Simulator logs of this project: states, inputs, wind and mass under their model names.
format: csv
time: {column: time, unit: s}
# The simulator holds every command over its control step (zero-order hold).
input_interpolation: hold
signals:
  north:             {column: north, unit: "m"}
  east:              {column: east, unit: "m"}
  down:              {column: down, unit: "m"}
  v_north:           {column: v_north, unit: "m/s"}
  v_east:            {column: v_east, unit: "m/s"}
  v_down:            {column: v_down, unit: "m/s"}
  roll:              {column: roll, unit: "rad"}
  pitch:             {column: pitch, unit: "rad"}
  yaw:               {column: yaw, unit: "rad"}
  roll_rate:         {column: roll_rate, unit: "rad/s"}
  pitch_rate:        {column: pitch_rate, unit: "rad/s"}
  yaw_rate:          {column: yaw_rate, unit: "rad/s"}
  flap_lon:          {column: flap_lon, unit: "rad", optional: true}
  flap_lat:          {column: flap_lat, unit: "rad", optional: true}
  flybar_lon:        {column: flybar_lon, unit: "rad", optional: true}
  flybar_lat:        {column: flybar_lat, unit: "rad", optional: true}
  yaw_gyro_integral: {column: yaw_gyro_integral, unit: "s", optional: true}
  delta_lat:         {column: delta_lat, unit: "1"}
  delta_lon:         {column: delta_lon, unit: "1"}
  delta_col:         {column: delta_col, unit: "1"}
  delta_ped:         {column: delta_ped, unit: "1"}
  wind_north:        {column: wind_north, unit: "m/s", optional: true}
  wind_east:         {column: wind_east, unit: "m/s", optional: true}
  wind_down:         {column: wind_down, unit: "m/s", optional: true}
  wind_body_x:       {column: wind_body_x, unit: "m/s", optional: true}
  wind_body_y:       {column: wind_body_y, unit: "m/s", optional: true}
  wind_body_z:       {column: wind_body_z, unit: "m/s", optional: true}
  mass:              {column: mass, unit: "kg", optional: true}
  accel_x:           {column: accel_x, unit: "m/s^2", optional: true}
  accel_y:           {column: accel_y, unit: "m/s^2", optional: true}
  accel_z:           {column: accel_z, unit: "m/s^2", optional: true}
