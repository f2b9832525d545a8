# Hover at 10 m for 30 s: the simplest scenario, a template for your own.
name: hover
description: Hover at 10 m altitude, heading 0, calm air.
duration_s: 30
parameters: zhou2017_reconstructed
initial_state:
  trim: true
reference:
  type: hover
  position_m: [0, 0, -10]
  yaw_rad: 0
controller:
  name: pid
  gains:
    pid: {file: gains/pid.yaml}
    backstepping: {file: gains/backstepping.yaml}
    backstepping_full_weights: {file: [gains/backstepping.yaml, gains/full_weights.yaml]}
