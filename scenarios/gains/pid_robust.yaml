# Gains of pid tuned by heli tune (docs/tuning.md); layer this file on scenarios/gains/pid.yaml (only the tuned keys are here).
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml --controller pid --evaluations 300 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --limit-cycle-weight 1 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 3901.04 -> 2.32896 in 300 candidates x 20 simulations, 94.8 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# The tuned gains, scenario by scenario and case by case (position / yaw rms,
# saturated fraction of lat/lon/col/ped, verdict):
#   simulation_1 nominal: 0.174 m / 0.0453 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.138 m / 0.0212 rad, saturated 0/0/0/0 %, ok
#   simulation_1 delay: 0.175 m / 0.0528 rad, saturated 0/0/0/0 %, ok
#   simulation_1 servos: 0.175 m / 0.048 rad, saturated 0/0/0/0 %, ok
#   simulation_1 sensors_ekf: 0.29 m / 0.0489 rad, saturated 0/0/0/0 %, ok
#   simulation_1 design_model: 0.174 m / 0.0453 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 0.593 m / 0.00276 rad, saturated 0/0/0/0 %, ok
#   simulation_2 loop_gain: 0.496 m / 0.00133 rad, saturated 0.53/0/0/0 %, ok
#   simulation_2 delay: 0.593 m / 0.0034 rad, saturated 0.58/0/0.27/0 %, ok
#   simulation_2 servos: 0.592 m / 0.00306 rad, saturated 0.52/0/0.15/0 %, ok
#   simulation_2 sensors_ekf: 0.752 m / 0.00617 rad, saturated 0/0/0/0 %, ok
#   simulation_2 design_model: 0.593 m / 0.00276 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps nominal: 0.13 m / 0.0302 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.12 m / 0.0151 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.13 m / 0.0302 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps servos: 0.13 m / 0.0302 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.352 m / 0.0325 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps design_model: 0.13 m / 0.0302 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.349 m / 0.0558 rad, saturated 0/0/0/0.1 %, ok
#   simulation_2_realistic nominal: 0.766 m / 0.00966 rad, saturated 0.37/0/0.35/0 %, ok
kp_z_per_m: 1.7758979448311027    # start 0.9362, searched in [0.1872, 4.681]
ki_z_per_m_s: 0.03414689340816814    # start 0.01617, searched in [0.003234, 0.08086]
kd_z_s_per_m: 0.1372115477929397    # start 0.06458, searched in [0.01292, 0.3229]
kp_x_per_m: 0.5036468312423068    # start 0.614, searched in [0.1228, 3.07]
kp_y_per_m: 0.5036468312423068    # start 0.614, searched in [0.1228, 3.07]
ki_x_per_m_s: 0.016541030490789973    # start 0.006877, searched in [0.001375, 0.03438]
ki_y_per_m_s: 0.016541030490789973    # start 0.006877, searched in [0.001375, 0.03438]
kd_x_s_per_m: 0.9988010905343851    # start 1.649, searched in [0.3297, 8.243]
kd_y_s_per_m: 0.9988010905343851    # start 1.649, searched in [0.3297, 8.243]
k_pitch_per_rad: 1.0280230164229156    # start 0.5039, searched in [0.1008, 2.52]
k_roll_per_rad: 1.0280230164229156    # start 0.5039, searched in [0.1008, 2.52]
k_pitch_rate_s_per_rad: 0.07774057267747955    # start 0.08753, searched in [0.01751, 0.4377]
k_roll_rate_s_per_rad: 0.07774057267747955    # start 0.08753, searched in [0.01751, 0.4377]
kp_yaw_per_rad: 3.4608883627053455    # start 2.497, searched in [0.4995, 12.49]
ki_yaw_per_rad_s: 0.01441666549022239    # start 0.03423, searched in [0.006847, 0.1712]
kd_yaw_s_per_rad: 0.009431379478687819    # start 0.02055, searched in [0.004109, 0.1027]
