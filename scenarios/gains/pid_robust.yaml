# Gains of pid tuned by heli tune (docs/tuning.md); layer this file on scenarios/gains/pid.yaml (only the tuned keys are here).
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml --controller pid --evaluations 300 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --limit-cycle-weight 1 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 3963.1 -> 2.44637 in 300 candidates x 20 simulations, 104 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# The tuned gains, scenario by scenario and case by case (position / yaw rms,
# saturated fraction of lat/lon/col/ped, verdict):
#   simulation_1 nominal: 0.166 m / 0.0692 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.125 m / 0.0335 rad, saturated 0/0/0/0 %, ok
#   simulation_1 delay: 0.169 m / 0.0791 rad, saturated 0/0/0/0 %, ok
#   simulation_1 servos: 0.167 m / 0.0735 rad, saturated 0/0/0/0 %, ok
#   simulation_1 sensors_ekf: 0.283 m / 0.0718 rad, saturated 0/0/0/0 %, ok
#   simulation_1 design_model: 0.166 m / 0.0692 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 0.682 m / 0.0038 rad, saturated 0/0/0/0 %, ok
#   simulation_2 loop_gain: 0.554 m / 0.00187 rad, saturated 0.58/0/0/0 %, ok
#   simulation_2 delay: 0.683 m / 0.00649 rad, saturated 0.62/0/0/0 %, ok
#   simulation_2 servos: 0.682 m / 0.00467 rad, saturated 0.52/0/0/0 %, ok
#   simulation_2 sensors_ekf: 0.865 m / 0.00687 rad, saturated 0/0/0/0 %, ok
#   simulation_2 design_model: 0.682 m / 0.0038 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps nominal: 0.125 m / 0.0467 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.111 m / 0.0233 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.124 m / 0.0467 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps servos: 0.124 m / 0.0467 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.354 m / 0.0488 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps design_model: 0.125 m / 0.0467 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.302 m / 0.0815 rad, saturated 0/0/0/0 %, ok
#   simulation_2_realistic nominal: 0.775 m / 0.0125 rad, saturated 0.92/0/0/0 %, ok
kp_z_per_m: 0.7488421965112134    # start 0.9362, searched in [0.1872, 4.681]
ki_z_per_m_s: 0.01610703253455841    # start 0.01617, searched in [0.003234, 0.08086]
kd_z_s_per_m: 0.13053212496411423    # start 0.06458, searched in [0.01292, 0.3229]
kp_x_per_m: 0.41156641084831397    # start 0.614, searched in [0.1228, 3.07]
kp_y_per_m: 0.41156641084831397    # start 0.614, searched in [0.1228, 3.07]
ki_x_per_m_s: 0.005553975357320208    # start 0.006877, searched in [0.001375, 0.03438]
ki_y_per_m_s: 0.005553975357320208    # start 0.006877, searched in [0.001375, 0.03438]
kd_x_s_per_m: 1.1690718153884199    # start 1.649, searched in [0.3297, 8.243]
kd_y_s_per_m: 1.1690718153884199    # start 1.649, searched in [0.3297, 8.243]
k_pitch_per_rad: 0.892630061270152    # start 0.5039, searched in [0.1008, 2.52]
k_roll_per_rad: 0.892630061270152    # start 0.5039, searched in [0.1008, 2.52]
k_pitch_rate_s_per_rad: 0.09064922218636777    # start 0.08753, searched in [0.01751, 0.4377]
k_roll_rate_s_per_rad: 0.09064922218636777    # start 0.08753, searched in [0.01751, 0.4377]
kp_yaw_per_rad: 2.2380719920374417    # start 2.497, searched in [0.4995, 12.49]
ki_yaw_per_rad_s: 0.03899693214347954    # start 0.03423, searched in [0.006847, 0.1712]
kd_yaw_s_per_rad: 0.015252335676691193    # start 0.02055, searched in [0.004109, 0.1027]
