# Figure-eight at 3 m/s peak speed: a continuous reference with the nose along the path
# (issue 10).  Lemniscate of Gerono, 24 m along north by 12 m across, at 10 m altitude,
# entered from hover at the crossing point with a 10 s minimum-snap ramp of the phase
# rate (position continuous up to the snap, heading up to its jerk); then two laps at
# full pace.  Units are SI and named in the keys; docs/scenarios.md documents every key.
name: figure_eight_3mps
description: >-
  Figure-eight (lemniscate of Gerono) 24 m x 12 m at 10 m altitude, peak speed 3 m/s at
  the crossing, nose along the path; hover until t = 5 s, 10 s ramp-in, two laps.
duration_s: 90
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.01
  plant_substeps: 2
  input_limit: 1.0
initial_state:
  trim: true                  # hover trim at the crossing point, facing along the path
reference:
  type: figure_eight
  length_m: 24
  width_m: 12
  altitude_m: 10
  axis_heading_rad: 0         # long axis along north
  peak_speed_mps: 3
  start_s: 5
  ramp_s: 10
controller:
  name: pid
  derivatives: filter
  gains:
    pid: {file: gains/pid.yaml}
    backstepping: {file: gains/backstepping.yaml}
    backstepping_full_weights: {file: [gains/backstepping.yaml, gains/full_weights.yaml]}
metrics:
  window_start_s: 15          # after the ramp-in
  window_end_s: 90
