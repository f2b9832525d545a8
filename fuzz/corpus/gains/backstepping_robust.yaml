# Gains of backstepping tuned by heli tune (docs/tuning.md); layer this file on
# scenarios/gains/backstepping.yaml and scenarios/gains/backstepping_force_balance.yaml:
#   file: [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
# (only the tuned keys are here).  Retuned with the force-balance mass estimator, starting
# from the previous version of this file (tuned with the paper's mass law, which the noise
# of the realistic loop drove between 0.9 and 7 kg: 98 % saturated there).
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml --controller backstepping --set 'controller.gains.backstepping.file=[gains/backstepping.yaml,gains/backstepping_robust.yaml,gains/backstepping_force_balance.yaml]' --evaluations 200 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 811.346 -> 116.322 in 200 candidates x 20 simulations, 571 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# NOT MET: 3 of 20 cases fail or saturate beyond their limit (simulation_2 loop_gain, simulation_1_realistic nominal, simulation_2_realistic nominal).
# The tuned gains, scenario by scenario and case by case (position / yaw rms,
# saturated fraction of lat/lon/col/ped, verdict):
#   simulation_1 nominal: 0.0567 m / 0.00203 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.0721 m / 0.0234 rad, saturated 0/0/0/0 %, ok
#   simulation_1 delay: 0.0565 m / 0.00558 rad, saturated 0/0/0/0 %, ok
#   simulation_1 servos: 0.0565 m / 0.00377 rad, saturated 0/0/0/0 %, ok
#   simulation_1 sensors_ekf: 0.249 m / 0.00966 rad, saturated 0.12/1.2/0/0 %, ok
#   simulation_1 design_model: 0.0541 m / 0.00203 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 0.933 m / 4.96e-05 rad, saturated 0.62/0/0/0 %, ok
#   simulation_2 loop_gain: 0.646 m / 0.00164 rad, saturated 3/7.1/0/0 %, saturated 10.1 % > 5 %
#   simulation_2 delay: 0.934 m / 0.000387 rad, saturated 0.67/0/0.1/0 %, ok
#   simulation_2 servos: 0.934 m / 0.000134 rad, saturated 0.65/0/0.05/0 %, ok
#   simulation_2 sensors_ekf: 1.11 m / 0.00607 rad, saturated 1/1.3/0/0 %, ok
#   simulation_2 design_model: 0.93 m / 4.38e-05 rad, saturated 0.72/0/0/0 %, ok
#   figure_eight_3mps nominal: 0.047 m / 0.000131 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.0575 m / 0.0208 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.0469 m / 0.000701 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps servos: 0.0469 m / 0.000416 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.321 m / 0.00888 rad, saturated 0.056/1/0/0 %, ok
#   figure_eight_3mps design_model: 0.0445 m / 0.000131 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.27 m / 0.0192 rad, saturated 1.3/1.2/0/0 %, saturated 1.98 % > 1 %
#   simulation_2_realistic nominal: 0.974 m / 0.0082 rad, saturated 5/2.6/0.6/0 %, saturated 6.98 % > 1 %
k_p_north: 0.5894783080499105    # start 0.583, searched in [0.1166, 2.915]
k_p_east: 0.5894783080499105    # start 0.583, searched in [0.1166, 2.915]
k_v_north: 15.196470130128324    # start 15.13, searched in [3.025, 75.64]
k_v_east: 15.196470130128324    # start 15.13, searched in [3.025, 75.64]
k_r_north: 2.968487476458959    # start 3.904, searched in [0.7808, 19.52]
k_r_east: 2.968487476458959    # start 3.904, searched in [0.7808, 19.52]
k_w_p: 17.36429043951181    # start 18.13, searched in [3.627, 90.67]
k_w_q: 17.36429043951181    # start 18.13, searched in [3.627, 90.67]
k_z: 1.6745780424957488    # start 2.984, searched in [0.5968, 10]
k_psi: 3.242651734279235    # start 2.134, searched in [0.4268, 10.67]
k_yaw_rate: 9.009728082151762    # start 9.399, searched in [1.88, 46.99]
cross_term_weight: 0.012474740738182777    # start 0.004924, searched in [0, 1] (linear)
filter_v_natural_frequency_rad_s: 46.97410980880521    # start 44.72, searched in [8.944, 200]
filter_r_natural_frequency_rad_s: 179.88871642210574    # start 156.7, searched in [31.33, 400]
filter_psi_natural_frequency_rad_s: 68.41039918039017    # start 57.48, searched in [11.5, 200]
