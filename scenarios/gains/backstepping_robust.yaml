# Gains of backstepping tuned by heli tune (docs/tuning.md); layer this file on
# scenarios/gains/backstepping.yaml and scenarios/gains/backstepping_force_balance.yaml:
#   file: [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
# (only the tuned keys are here).  Third tuning, in steps: from the second version of this file
# (git history; it failed simulation 2's loop-gain margin, 10.1 % saturated in a 10 Hz limit
# cycle) with the alpha_V filter's natural frequency lowered from 47 to 30 rad/s, 300 candidates
# (every margin met, J 153 -> 6.07); then from that result under the rule with the limit-cycle
# term (J 29.5 -> 27.4, then 30.4 -> 28.7 with the force-balance estimator's 0.2 kg take-off
# mass uncertainty); last, the command below, once the realistic presets had the EKF's output
# stage (estimator.output_time_constant_s 0.25 s: the fixes' steps had made the filter
# source's cyclic chatter at their rate).  The first two versions: the paper's mass law (98 %
# saturated in the realistic loop), then the force-balance mass estimator.
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml --controller backstepping --set 'controller.gains.backstepping.file=[gains/backstepping.yaml,gains/backstepping_robust.yaml,gains/backstepping_force_balance.yaml]' --evaluations 300 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --limit-cycle-weight 1 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 17.9118 -> 8.68112 in 300 candidates x 20 simulations, 371 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# NOT MET: 1 of 20 cases fail or saturate beyond their limit (simulation_2_realistic nominal).
# The tuned gains, scenario by scenario and case by case (position / yaw rms,
# saturated fraction of lat/lon/col/ped, verdict):
#   simulation_1 nominal: 0.0815 m / 0.000953 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.117 m / 0.013 rad, saturated 0/0/0/0 %, ok
#   simulation_1 delay: 0.0811 m / 0.00317 rad, saturated 0/0/0/0 %, ok
#   simulation_1 servos: 0.0812 m / 0.00206 rad, saturated 0/0/0/0 %, ok
#   simulation_1 sensors_ekf: 0.256 m / 0.01 rad, saturated 0/0.06/0/0 %, ok
#   simulation_1 design_model: 0.0799 m / 0.000953 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 0.887 m / 3.06e-05 rad, saturated 0.73/0/0/0 %, ok
#   simulation_2 loop_gain: 0.753 m / 0.000978 rad, saturated 3.1/0/0/0 %, ok
#   simulation_2 delay: 0.885 m / 0.000403 rad, saturated 0.78/0/0.083/0 %, ok
#   simulation_2 servos: 0.885 m / 9.95e-05 rad, saturated 0.77/0/0.033/0 %, ok
#   simulation_2 sensors_ekf: 1.08 m / 0.0065 rad, saturated 1.6/0.083/0/0 %, ok
#   simulation_2 design_model: 0.884 m / 2.47e-05 rad, saturated 0.8/0/0/0 %, ok
#   figure_eight_3mps nominal: 0.069 m / 5.87e-05 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.0849 m / 0.0112 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.0688 m / 0.000378 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps servos: 0.0688 m / 0.000222 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.334 m / 0.0096 rad, saturated 0/0.044/0/0 %, ok
#   figure_eight_3mps design_model: 0.0674 m / 5.87e-05 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.273 m / 0.0159 rad, saturated 0.1/0/0/0 %, ok
#   simulation_2_realistic nominal: 0.93 m / 0.00831 rad, saturated 3.1/0.73/0.53/0 %, saturated 3.47 % > 1 %; limit cycle on delta_lon, delta_ped
k_p_north: 0.5134980884198805    # start 0.4846, searched in [0.1, 2.423]
k_p_east: 0.5134980884198805    # start 0.4846, searched in [0.1, 2.423]
k_v_north: 12.619268858394937    # start 13.28, searched in [2.655, 66.39]
k_v_east: 12.619268858394937    # start 13.28, searched in [2.655, 66.39]
k_r_north: 3.416436374221408    # start 3.445, searched in [0.6891, 17.23]
k_r_east: 3.416436374221408    # start 3.445, searched in [0.6891, 17.23]
k_w_p: 18.605865957411282    # start 18.47, searched in [3.693, 92.33]
k_w_q: 18.605865957411282    # start 18.47, searched in [3.693, 92.33]
k_z: 0.9559269409812536    # start 1.332, searched in [0.2665, 6.662]
k_psi: 4.315778728749525    # start 3.94, searched in [0.788, 19.7]
k_yaw_rate: 12.75055707691597    # start 11.27, searched in [2.253, 50]
cross_term_weight: 0.018933038456576512    # start 0.01798, searched in [0, 1] (linear)
filter_v_natural_frequency_rad_s: 22.618032022631184    # start 22.72, searched in [5, 113.6]
filter_r_natural_frequency_rad_s: 303.15662815391505    # start 257.1, searched in [51.41, 400]
filter_psi_natural_frequency_rad_s: 100.61093057667829    # start 95.95, searched in [19.19, 200]
