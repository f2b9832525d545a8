# Gains of backstepping tuned by heli tune (docs/tuning.md); layer this file on scenarios/gains/backstepping.yaml (only the tuned keys are here).
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml --controller backstepping --set 'controller.gains.backstepping.k_w_p=15' --set 'controller.gains.backstepping.k_w_q=15' --evaluations 300 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 4597.46 -> 813.102 in 300 candidates x 20 simulations, 311 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# NOT MET: 6 of 20 cases fail or saturate beyond their limit (simulation_1 delay, simulation_2 delay, simulation_2 servos, figure_eight_3mps delay, simulation_1_realistic nominal, simulation_2_realistic nominal).
# The tuned gains, scenario by scenario and case by case (position / yaw rms,
# saturated fraction of lat/lon/col/ped, verdict):
#   simulation_1 nominal: 0.0522 m / 0.00265 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.0625 m / 0.0313 rad, saturated 0/0/0/0 %, ok
#   simulation_1 delay: 0.0907 m / 0.00701 rad, saturated 0/61/0.06/0 %, saturated 61.4 % > 5 %
#   simulation_1 servos: 0.0517 m / 0.00464 rad, saturated 0/0/0.02/0 %, ok
#   simulation_1 sensors_ekf: 0.25 m / 0.00933 rad, saturated 0.14/1.3/0/0 %, ok
#   simulation_1 design_model: 0.0497 m / 0.00265 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 1.48 m / 0.000124 rad, saturated 0.93/0/0.017/0 %, ok
#   simulation_2 loop_gain: 1.3 m / 0.00285 rad, saturated 2.1/0.067/0.05/0 %, ok
#   simulation_2 delay: 1.56 m / 0.0263 rad, saturated 19/54/3.8/16 %, saturated 69.7 % > 5 %
#   simulation_2 servos: 1.48 m / 0.0216 rad, saturated 3.6/39/0.75/8.5 %, saturated 45.9 % > 5 %
#   simulation_2 sensors_ekf: 1.65 m / 0.00678 rad, saturated 1.9/1.7/0.083/0.67 %, ok
#   simulation_2 design_model: 1.48 m / 0.000128 rad, saturated 0.85/0/0.017/0 %, ok
#   figure_eight_3mps nominal: 0.0468 m / 0.000198 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.0519 m / 0.0297 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.0518 m / 0.0106 rad, saturated 0/59/0.033/0 %, saturated 58.6 % > 5 %
#   figure_eight_3mps servos: 0.0467 m / 0.000584 rad, saturated 0/0/0.011/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.315 m / 0.00836 rad, saturated 0.022/0.83/0/0 %, ok
#   figure_eight_3mps design_model: 0.0443 m / 0.000198 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.658 m / 0.0204 rad, saturated 71/67/69/0.26 %, saturated 97.8 % > 1 %
#   simulation_2_realistic nominal: 1.41 m / 0.155 rad, saturated 61/50/45/6.3 %, saturated 92.2 % > 1 %
k_p_north: 0.582961564092407    # start 1, searched in [0.2, 5]
k_p_east: 0.582961564092407    # start 1, searched in [0.2, 5]
k_v_north: 15.127333353808178    # start 15, searched in [3, 75]
k_v_east: 15.127333353808178    # start 15, searched in [3, 75]
k_r_north: 3.9042006635365154    # start 5, searched in [1, 25]
k_r_east: 3.9042006635365154    # start 5, searched in [1, 25]
k_w_p: 18.13347702803122    # start 15, searched in [3, 75]
k_w_q: 18.13347702803122    # start 15, searched in [3, 75]
k_z: 2.9837920099089232    # start 1.5, searched in [0.3, 7.5]
k_psi: 2.1339467914344628    # start 2, searched in [0.4, 10]
k_yaw_rate: 9.398880685936271    # start 8, searched in [1.6, 40]
cross_term_weight: 0.004923865752663181    # start 0.05, searched in [0, 1] (linear)
filter_v_natural_frequency_rad_s: 44.71925655706436    # start 40, searched in [8, 200]
filter_r_natural_frequency_rad_s: 156.6737605330986    # start 120, searched in [24, 400]
filter_psi_natural_frequency_rad_s: 57.47747045738004    # start 40, searched in [8, 200]
