# Simulation 1 of Zhou et al. 2017 in the loop a real helicopter flies (issue 9): the
# manoeuvre and events of scenarios/simulation_1.yaml with servos, delay, sensors, the EKF
# and a wrong design model.  The PID flies its robust gains (gains/pid_robust.yaml, retuned
# under the margins of docs/tuning.md, layered on the paper's gains/pid.yaml), the
# backstepping its robust gains with the force-balance mass estimator
# (gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml; the full-weight
# variant the same, layered on gains/full_weights.yaml); the paper's
# gains: --set 'controller.gains.pid.file=gains/pid.yaml',
# --set 'controller.gains.backstepping.file=gains/backstepping.yaml'.  docs/scenarios.md and
# docs/estimator.md document every key.
name: simulation_1_realistic
description: >-
  Square of side 20 m at 10 m altitude, minimum-jerk legs of 10 s from t = 5 s stopping at
  each corner, nose along the leg; 1.495 kg payload dropped at t = 25 s (7.495 -> 6.0 kg).
  Realistic loop: typical digital servos, 20 ms of extra input delay, typical sensors with
  a standalone GNSS receiver through the INS/GNSS EKF, and a design model 10-20 % wrong in
  inertia, rotor time constant and linkage gains.
duration_s: 50
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.01      # the paper's fixed step
  plant_substeps: 2           # RK4 steps of 5 ms per control period
  input_limit: 1.0
  input_delay_s: 0.02         # computation and bus latency, on top of the servos' frame delay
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
actuators:
  preset: typical_digital_servo   # params/actuators/typical_digital_servo.yaml (sources there)
sensors:
  # A standalone u-blox M8-class receiver, its position error white plus correlated (2.5 m
  # CEP in all, drifting about 0.5 m per axis over the flight); the RTK variant:
  # simulation_1_realistic_rtk.yaml.  params/sensors/typical_small_helicopter_standalone.yaml
  # (sources there).
  preset: typical_small_helicopter_standalone
  seed: 1
estimator:
  type: ekf                   # the controllers read the EKF estimate and the rotor-state observer
  initial_error:              # the filter starts at t = 0 from truth + these errors
    position_m: [0.5, -0.5, 0.3]
    velocity_mps: [0.05, -0.05, 0.02]
    attitude_rad: [0.01, -0.01, 0.05]
  output_time_constant_s: 0.25  # each fix's correction reaches the controller over 0.25 s, as
                                # PX4 EKF2's output filter (EKF2_TAU_POS, EKF2_TAU_VEL)
controller:
  design_parameter_scale:     # what the controllers believe, against the plant (the truth)
    inertia_xx: 1.15
    inertia_yy: 0.85
    inertia_zz: 1.1
    rotor_time_constant: 0.8
    lon_linkage_gain: 1.15
    lat_linkage_gain: 0.85
  name: pid
  derivatives: filter
  gains:
    pid: {file: [gains/pid.yaml, gains/pid_robust.yaml]}   # retuned under the margins (docs/tuning.md)
    backstepping: {file: [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]}
    # The full-weight variant flies the least-parameter variant's robust gains (not tuned by
    # itself: docs/tuning.md).
    backstepping_full_weights:
      file: [gains/backstepping.yaml, gains/full_weights.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
metrics:
  window_start_s: 5           # after the first 5 s of hover (settling of the mass estimate)
  window_end_s: 50
