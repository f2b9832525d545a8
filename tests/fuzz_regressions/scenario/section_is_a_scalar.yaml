# Simulation 2 of Zhou et al. 2017 (Sect. 5.2): descending spir# Simulation 2 of Zhou et al. 2017 (Sect. 5.2): descending spiral with a body-axis , y and z axes from t = 30 s.
duration_s: 60
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.01
  plant_substeps: 2
  input_limit: 1.0
initial_state:
  trim: true                  # trimmed on the spiral's start velocity (3.14 m/s north)
reference:
  type:al with a ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿbody-axis gust.
# Reference: controller-reconstruction.md 5.2 (eq. 86') and 5.3 (gust reading G1, a
# sustained step of 9 m/s on each body axis from t = 30 s).
name: simulation_2
description: >-
  spiral
  radius_m: 5
  period_s: 10
  start_alt Descending spiral of radius 5 m, 10 s per revolution, from 20 m altitude at 5.2 m/s,
  heading 0itude_m: 20
  descen; wit_rn