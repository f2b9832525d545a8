# The estimator that `heli replay --estimator-only` runs on the PX4 sample log
# (../shared/data/px4/sample.ulg, identification/mappings/px4_sample_replay.yaml; docs/flight.md,
# "Replay"): the EKF predicting with the log's IMU (about 250 Hz, a 4 ms step), aided by a
# held position (the log has no GNSS): a fix of zero position and velocity at 5 Hz with
# the loose accuracies below, as PX4's EKF2 fuses a fake position when it has no aiding.
# The plant and the reference only give the scenario its form: nothing is flown.
name: px4_sample_replay
description: >-
  EKF of a replay of the PX4 sample log: IMU at 250 Hz, position held about the start.
duration_s: 1
parameters: zhou2017_reconstructed
simulation:
  control_period_s: 0.004
initial_state:
  trim: false
reference:
  type: hover
  position_m: [0, 0, 0]
  yaw_rad: 0
sensors:
  seed: 1
  imu:
    enabled: true
    rate_hz: 250
    gyro:
      noise_density_rad_s_sqrt_hz: 2.0e-3      # a 2017 MPU-6000 class part, with vibration
      bias_random_walk_rad_s2_sqrt_hz: 4.0e-5
    accel:
      noise_density_mps2_sqrt_hz: 0.05          # vibration of a multicopter's frame
      bias_random_walk_mps3_sqrt_hz: 2.0e-3
  gnss:
    enabled: true
    rate_hz: 5
    latency_s: 0
    position_std_horizontal_m: 2.0   # the vehicle carried about within metres of its start
    position_std_vertical_m: 2.0
    velocity_std_horizontal_mps: 1.0
    velocity_std_vertical_mps: 1.0
estimator:
  type: ekf
controller:
  name: pid
  gains:
    pid: {file: gains/pid.yaml}
