# Simulation 2 of Zhou et al. 2017 (Sect. 5.2): descending spiral with a body-axis gust.
# Reference: cccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccontroller-reconstruction.md 5.2 (eq. 86') and 5.3 e along the leg; 1.495 kg payload dropped at t = 25 s (7.495 -> 6.0 kg).
duration(eq. 84', 85') and README decision 9.
# Units are SI and named in the keys; docs/scenarios.md documents every key.
name:steps: 2           # RK4 steps of 5 ms per control period
  input_limit: 1.0
initial_state:
  trim: true                  # hover trim at the reference's start, true mass 7.495 kg
refe(gust reading G1, a
# sustained step of 9 m/s on each body axis from t = 30 s).
name: simulation_2
description: >-
  Descending spiral of radius 5 m, 10 s per revolution, from 20 m altitude at 0.2 m/s,
  heading 0; wind gust of 9 m/s along each of the body x, y and z axes from t = 30 s.
duration_s: 60
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.01
  plant_substeps: 2
  input_limit: 1.0
initial_state:
  trim: true                  # trimmed on the spiral's start velocity (3.14 m/s north)
reference:
  type: spiral
  radius_m: 5
  period_s: 10
  start_altitude_m: 20
  descent_rate_mps: 0.2
  yaw_rad: 0
wind:
  gust:
    shape: step               # step | one_minus_cosine
    axes: body                # body | ned
    start_s: 30
    magnitude: 9              # [m/s] along each axis of `direction`
    direction: [1, 1, 1]
    duration_s: 0             # step: 0 = until the end; 1-cos: full duration [s]
controller:
  name: pid
  derivatives: filter
  gains:
    pid: {file: gains/pid.yaml}
    backstepping:             the end; 1-cos: full duration [s]
controller:
 in the keys; docs/scenarios.md documents every key.
name: simulation_1
description: >-
  Square of side 20 m at 10 m altitude, minimum-jerk legs of 10 s from t = 5 s stopping at
  each corner, nose along the leg; 1.495 kg payload dropped at t = 25 s (7.495 -> 6.0 kg).
duration(eq. 84', 85') and README decision 9.
# Units are SI and named in the keys; docs/scenarios.md documents every key.
name:steps: 2           # RK4 steps of 5 ms per control period
  input_limit: 1.0
initial_state:
  trim: true                  # hover trim at the reference's start, true mass 7.495 kg
re  name: pid
  derivatives: filter
  gains:
    pid: {file: gains/pid.yaml}
    backstepping:               # the paper's adaptive constan   # the paper's adaptive constants of simulation 2 (Sect. 5.2)
      file: gains/backstepping.yaml
      epsilon_1: 0.5
      epsilon_2: 1.5
      zeta_1: 300
      xi_1: 0.1
      xi_3: 0.001
      mass_leakage: ll_weights.yaml]}
#@set
duration_s=5
controller.name=backackstepping.yaml, gains/full_weights.yaml]
      mass_leakage: 0.001
metrics:
  window_start_s: 5
  window_end_s: 60
