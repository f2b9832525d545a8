# Hover in moderate turbulence with an updraft: the disturbance-rejection case of the tuning
# set (docs/tuning.md, issue 23).  Dryden turbulence of MIL-F-8785C at low altitude,
# sigma 1.5 m/s per axis (moderate: W20 = 30 kt, sigma = 0.1 W20), scale length 50 m, the
# frozen field carried past at 5 m/s; then a 1-cos updraft of 4 m/s peak lasting 4 s at
# t = 20 s (a thermal or a ridge lift crossed at hover), on top of the turbulence.
# Units are SI and named in the keys; docs/scenarios.md documents every key.
name: hover_turbulence_updraft
description: >-
  Hover at 10 m altitude, heading 0, in Dryden turbulence of 1.5 m/s per axis with a 1-cos
  updraft of 4 m/s peak over 4 s at t = 20 s.
duration_s: 40
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.01
  plant_substeps: 2
  input_limit: 1.0
initial_state:
  trim: true
reference:
  type: hover
  position_m: [0, 0, -10]
  yaw_rad: 0
wind:
  gust:
    shape: one_minus_cosine
    axes: ned
    start_s: 20
    magnitude: 4              # [m/s] peak, upward
    direction: [0, 0, -1]
    duration_s: 4
  turbulence:
    seed: 8785
    intensity_mps: 1.5
    scale_length_m: 50
    airspeed_mps: 5
controller:
  name: pid
  derivatives: filter
  gains:
    pid: {file: gains/pid.yaml}
    backstepping: {file: gains/backstepping.yaml}
    backstepping_full_weights: {file: [gains/backstepping.yaml, gains/full_weights.yaml]}
metrics:
  window_start_s: 5
  window_end_s: 40
