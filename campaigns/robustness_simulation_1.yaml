# Robustness of every controller on the paper's simulation 1 (square with the airdrop),
# in the ideal loop and in the realistic one (servos, delay, sensors through the EKF):
# the real helicopter differs from what the controllers were designed for.  Format:
# docs/campaigns.md.  Run (results in out/robustness_simulation_1/):
#
#   build/bin/heli campaign campaigns/robustness_simulation_1.yaml
#
# Dispersions (uniform unless said):
#   design model: inertias +-20 %, rotor time constant and linkage gains +-30 %
#     (controller.design_parameter_scale: what the controllers believe, against the plant;
#     in the realistic scenario these replace its fixed 10-20 % errors);
#   take-off mass 6-9 kg (plant_parameters.mass; the controllers still believe the set's
#     7.495 kg); the airdrop still leaves the 6.0 kg vehicle at t = 25 s;
#   a 1-cos gust of 0-13 m/s lasting 3 s, horizontal, in a random direction, at a random
#     time between 5 and 45 s;
#   Dryden turbulence, intensity 0-1.5 m/s per axis (MIL-F-8785C light to moderate at
#     low altitude: sigma = 0.1 W20 with W20 = 15-30 kt), scale length 50 m, its own seed;
#   transport delay 0-40 ms between the controller and the actuators
#     (simulation.input_delay_s; in the realistic scenario on top of the servos' 2-3 ms).
# Failure: a divergence, or over the metrics window a position error above 3 m (heli
# gust-sweep's default) or a heading error above 0.5 rad (gust-sweep's 0.35 rad would sit
# just above the PID's nominal heading lag at the square's corners, 0.33 rad).
name: robustness_simulation_1
description: >-
  Simulation 1 (ideal and realistic loop) with every controller over design-model errors,
  take-off mass, gusts, turbulence and delay.
scenarios:
  - ../scenarios/simulation_1.yaml
  - ../scenarios/simulation_1_realistic.yaml
# Every controller with the paper's gains, and the PID and backstepping retuned under
# margins (docs/tuning.md: gains/*_robust.yaml layered on the paper's); each label names
# its gains explicitly, since the realistic scenario's default PID gains are the robust ones.
controllers:
  - {name: pid, label: pid, set: {controller.gains.pid.file: gains/pid.yaml}}
  - {name: pid, label: pid_robust, set: {controller.gains.pid.file: [gains/pid.yaml, gains/pid_robust.yaml]}}
  - {name: backstepping, label: backstepping, set: {controller.gains.backstepping.file: gains/backstepping.yaml}}
  - name: backstepping
    label: backstepping_robust
    set:
      controller.gains.backstepping.file:
        [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
  # The same gains with the paper's velocity law (no disturbance feedforward): what the
  # compensation buys (docs/backstepping.md).
  - name: backstepping
    label: backstepping_robust_no_compensation
    set:
      controller.gains.backstepping.file:
        [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
      controller.gains.backstepping.disturbance_compensation: false
  - name: backstepping
    label: backstepping_robust_model
    set:
      controller.derivatives: model
      controller.gains.backstepping.file:
        [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
  - name: backstepping_full_weights
    label: backstepping_full_weights
    set: {controller.gains.backstepping_full_weights.file: [gains/backstepping.yaml, gains/full_weights.yaml]}
  - name: backstepping_full_weights
    label: backstepping_full_weights_robust
    set:
      controller.gains.backstepping_full_weights.file:
        [gains/backstepping.yaml, gains/full_weights.yaml, gains/backstepping_robust.yaml,
         gains/backstepping_force_balance.yaml]
samples: 200
seed: 20170610
sampling: latin_hypercube
set:
  wind.gust: {shape: one_minus_cosine, axes: ned, start_s: 5, magnitude: 0, direction: [1, 0, 0], duration_s: 3}
  wind.turbulence: {seed: 1, intensity_mps: 0, scale_length_m: 50, airspeed_mps: 5}
dispersions:
  - {key: controller.design_parameter_scale.inertia_xx, distribution: uniform, min: 0.8, max: 1.2}
  - {key: controller.design_parameter_scale.inertia_yy, distribution: uniform, min: 0.8, max: 1.2}
  - {key: controller.design_parameter_scale.inertia_zz, distribution: uniform, min: 0.8, max: 1.2}
  - {key: controller.design_parameter_scale.rotor_time_constant, distribution: uniform, min: 0.7, max: 1.3}
  - {key: controller.design_parameter_scale.lon_linkage_gain, distribution: uniform, min: 0.7, max: 1.3}
  - {key: controller.design_parameter_scale.lat_linkage_gain, distribution: uniform, min: 0.7, max: 1.3}
  - {key: plant_parameters.mass, distribution: uniform, min: 6.0, max: 9.0}
  - {key: wind.gust.magnitude, distribution: uniform, min: 0, max: 13}
  - {key: wind.gust.direction, distribution: direction, plane: horizontal}
  - {key: wind.gust.start_s, distribution: uniform, min: 5, max: 45}
  - {key: wind.turbulence.intensity_mps, distribution: uniform, min: 0, max: 1.5}
  - {key: wind.turbulence.seed, distribution: seed}
  - {key: simulation.input_delay_s, distribution: uniform, min: 0, max: 0.04}
failure:
  max_position_error_m: 3.0
  max_yaw_error_rad: 0.5
