# Gains of backstepping tuned by heli tune (docs/tuning.md); layer this file on
# scenarios/gains/backstepping.yaml and scenarios/gains/backstepping_force_balance.yaml:
#   file: [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
# (only the tuned keys are here).  Third tuning, in two steps: from the second version of this
# file (git history; it failed simulation 2's loop-gain margin, 10.1 % saturated in a 10 Hz
# limit cycle) with the alpha_V filter's natural frequency lowered from 47 to 30 rad/s, 300
# candidates (all margins met, J 153 -> 6.07); then from that result under the rule with the
# limit-cycle term, twice (J 29.5 -> 27.4, then with the force-balance estimator's 0.2 kg
# take-off mass uncertainty, the command below).  The limit-cycle term stays: the filter
# source's cyclic swings at the GNSS fixes' rate in the realistic presets (docs/backstepping.md).
# The first two versions: the paper's mass law (98 % saturated in the realistic loop), then the
# force-balance mass estimator.
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml --controller backstepping --set 'controller.gains.backstepping.file=[gains/backstepping.yaml,gains/backstepping_robust.yaml,gains/backstepping_force_balance.yaml]' --evaluations 300 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --limit-cycle-weight 1 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 30.3884 -> 28.6869 in 301 candidates x 20 simulations, 367 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# NOT MET: 2 of 20 cases fail or saturate beyond their limit (simulation_1_realistic nominal, simulation_2_realistic nominal).
# The tuned gains, scenario by scenario and case by case (position / yaw rms,
# saturated fraction of lat/lon/col/ped, verdict):
#   simulation_1 nominal: 0.0655 m / 0.00116 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.0892 m / 0.0159 rad, saturated 0/0/0/0 %, ok
#   simulation_1 delay: 0.0652 m / 0.00379 rad, saturated 0/0/0/0 %, ok
#   simulation_1 servos: 0.0653 m / 0.00246 rad, saturated 0/0/0/0 %, ok
#   simulation_1 sensors_ekf: 0.25 m / 0.00985 rad, saturated 0/0.08/0/0 %, ok
#   simulation_1 design_model: 0.0633 m / 0.00116 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 0.948 m / 3.29e-05 rad, saturated 0.73/0/0/0 %, ok
#   simulation_2 loop_gain: 0.771 m / 0.0012 rad, saturated 3.4/0/0/0 %, ok
#   simulation_2 delay: 0.947 m / 0.000625 rad, saturated 0.77/0/0.1/0 %, ok
#   simulation_2 servos: 0.947 m / 0.000104 rad, saturated 0.77/0/0.05/0 %, ok
#   simulation_2 sensors_ekf: 1.13 m / 0.00641 rad, saturated 1.6/0.15/0/0 %, ok
#   simulation_2 design_model: 0.944 m / 2.7e-05 rad, saturated 0.8/0/0/0 %, ok
#   figure_eight_3mps nominal: 0.0542 m / 7.37e-05 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.0665 m / 0.0138 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.0541 m / 0.000466 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps servos: 0.0541 m / 0.000274 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.327 m / 0.00944 rad, saturated 0/0.1/0/0 %, ok
#   figure_eight_3mps design_model: 0.0519 m / 7.37e-05 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.268 m / 0.0212 rad, saturated 0.32/0.18/0/0.02 %, limit cycle on delta_lat, delta_lon
#   simulation_2_realistic nominal: 1 m / 0.00861 rad, saturated 3.1/1.3/0.57/0.017 %, saturated 3.87 % > 1 %; limit cycle on delta_lat, delta_lon, delta_ped
k_p_north: 0.48463045406077454    # start 0.4842, searched in [0.1, 2.421]
k_p_east: 0.48463045406077454    # start 0.4842, searched in [0.1, 2.421]
k_v_north: 13.277005121399489    # start 13.5, searched in [2.7, 67.51]
k_v_east: 13.277005121399489    # start 13.5, searched in [2.7, 67.51]
k_r_north: 3.44544148717984    # start 3.424, searched in [0.6847, 17.12]
k_r_east: 3.44544148717984    # start 3.424, searched in [0.6847, 17.12]
k_w_p: 18.465869007620448    # start 18.43, searched in [3.686, 92.15]
k_w_q: 18.465869007620448    # start 18.43, searched in [3.686, 92.15]
k_z: 1.3323816481236168    # start 1.357, searched in [0.2715, 6.787]
k_psi: 3.940088412569305    # start 3.896, searched in [0.7793, 19.48]
k_yaw_rate: 11.265996234280696    # start 11.26, searched in [2.253, 50]
cross_term_weight: 0.017978718123318138    # start 0.01794, searched in [0, 1] (linear)
filter_v_natural_frequency_rad_s: 22.717628093659442    # start 22.91, searched in [5, 114.5]
filter_r_natural_frequency_rad_s: 257.06719607784123    # start 232.6, searched in [46.51, 400]
filter_psi_natural_frequency_rad_s: 95.95388113866618    # start 82.74, searched in [16.55, 200]
