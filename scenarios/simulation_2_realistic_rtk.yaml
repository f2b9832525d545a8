# Simulation 2 of Zhou et al. 2017 in the realistic loop of simulation_2_realistic.yaml
# (servos, delay, sensors through the EKF, a wrong design model) with an RTK GNSS receiver
# instead of the standalone one: everything else equal, so that the two show how much of
# the tracking error is the estimate's (the summaries' control and estimation errors,
# docs/cli.md).  The gains, as there: the PID's robust gains, the backstepping's robust
# gains with the force-balance mass estimator.  docs/scenarios.md and docs/estimator.md
# document every key.
name: simulation_2_realistic_rtk
description: >-
  Descending spiral of radius 5 m, 10 s per revolution, from 20 m altitude at 0.2 m/s,
  heading 0; wind gust of 9 m/s along each of the body x, y and z axes from t = 30 s.
  Realistic loop: typical digital servos, 20 ms of extra input delay, typical sensors with
  an RTK GNSS receiver (centimetres) through the INS/GNSS EKF, and a design model 10-20 %
  wrong in inertia, rotor time constant and linkage gains.
duration_s: 60
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.01
  plant_substeps: 2
  input_limit: 1.0
  input_delay_s: 0.02         # computation and bus latency, on top of the servos' frame delay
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
actuators:
  preset: typical_digital_servo   # params/actuators/typical_digital_servo.yaml (sources there)
sensors:
  # A u-blox ZED-F9P-class receiver with RTK corrections (0.01 m + 1 ppm CEP, 10 Hz): the
  # loop of simulation_2_realistic.yaml with the estimate's error a few centimetres, so that
  # what remains is the controller's.  params/sensors/typical_small_helicopter_rtk.yaml
  # (sources there).
  preset: typical_small_helicopter_rtk
  seed: 2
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
    backstepping:               # the paper's adaptive constants of simulation 2 (Sect. 5.2)
      file: [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
      epsilon_1: 0.5
      epsilon_2: 1.5
      zeta_1: 300
      xi_1: 0.1
      xi_3: 0.001
      mass_leakage: 0.001
    # The full-weight variant flies the least-parameter variant's robust gains (not tuned by
    # itself: docs/tuning.md).
    backstepping_full_weights:
      file: [gains/backstepping.yaml, gains/full_weights.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
      mass_leakage: 0.001
metrics:
  window_start_s: 5
  window_end_s: 60
