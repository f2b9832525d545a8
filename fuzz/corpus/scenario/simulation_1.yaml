# Simulation 1 of Zhou et al. 2017 (Sect. 5.1): square trajectory with an airdrop.
# Reference: controller-reconstruction.md 5.1-5.2 (eq. 84', 85') and README decision 9.
# Units are SI and named in the keys; docs/scenarios.md documents every key.
name: simulation_1
description: >-
  Square of side 20 m at 10 m altitude, minimum-jerk legs of 10 s from t = 5 s stopping at
  each corner, nose along the leg; 1.495 kg payload dropped at t = 25 s (7.495 -> 6.0 kg).
duration_s: 50
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.01      # the paper's fixed step
  plant_substeps: 2           # RK4 steps of 5 ms per control period
  input_limit: 1.0
initial_state:
  trim: true                  # hover trim at the reference's start, true mass 7.495 kg
reference:
  type: square
  side_m: 20
  altitude_m: 10
  start_s: 5
  leg_duration_s: 10
  heading_blend_s: 1.5
events:
  - {type: mass_change, time_s: 25, mass_kg: 6.0}
controller:
  name: pid
  derivatives: filter
  gains:
    pid: {file: gains/pid.yaml}
    backstepping: {file: gains/backstepping.yaml}
    backstepping_full_weights: {file: [gains/backstepping.yaml, gains/full_weights.yaml]}
metrics:
  window_start_s: 5           # after the first 5 s of hover (settling of the mass estimate)
  window_end_s: 50
