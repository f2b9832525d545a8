# Gains of backstepping tuned by heli tune (docs/tuning.md); layer this file on
# scenarios/gains/backstepping.yaml and scenarios/gains/backstepping_force_balance.yaml:
#   file: [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
# Fourth version (issue 23): the law changes as well as the gains (docs/backstepping.md
# "Disturbance compensation"), because the third version (git history) held its margins only in
# calm air: simulation 2's gust left 0.887 m rms against the robust PID's 0.593 m, and Dryden
# turbulence with +40 ms of delay put the longitudinal cyclic into a 3-4 Hz limit cycle (25 %
# saturated) for every gain set tried by hand.  Three changes, chosen by measurement:
#   * disturbance_compensation: the velocity disturbance observer's horizontal estimate fed
#     forward (integral action the paper's velocity law lacks); its bandwidth tuned with the gains;
#   * sigma-modification and projection of the heave network (xi_3 = 0.03, max_gamma_hat_3 = 80):
#     with the paper's xi_3 = 1e-4 Gamma_hat_3 grew without bound in turbulence (0 -> 28 in 20 s,
#     to 480 in an updraft), raising the heave loop's gain until the loops limit-cycled.  With the
#     leakage it settles near 0.014 / xi_3 in turbulence and still rises in a large vertical gust
#     (simulation 2's 9 m/s body-axis step), bounded there;
#   * heave_bias_gain = 20 N/m: the law's heave-disturbance estimate (0 in the paper) for the
#     vertical disturbance the leaking network no longer holds.
# Tuned in two runs from the third version's gains with the compensation on (bandwidth start
# 0.5 rad/s): 150 candidates (J 234 -> 115; turbulence + 40 ms still failed, 12.9 % saturated),
# then the command below with max_gamma_hat_3 = 8 and heave_bias_gain = 20 (every case held);
# last, by hand, the bound 8 replaced by xi_3 = 0.03 and the bound 80, because the bound alone
# left 3.3 m of altitude error in simulation_2_realistic's vertical gust (the table below is of
# the file as shipped, measured again with heli sim).
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/hover_turbulence_updraft.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml scenarios/simulation_1_realistic_rtk.yaml scenarios/simulation_2_realistic_rtk.yaml --controller backstepping --set 'controller.gains.backstepping.file=[gains/backstepping.yaml,gains/backstepping_robust.yaml,gains/backstepping_force_balance.yaml]' --set 'controller.gains.backstepping.max_gamma_hat=[1000,1000,8,1000]' --set 'controller.gains.backstepping.heave_bias_gain=20' --evaluations 150 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --oscillation-weight 1 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 9.99192 -> 6.25573 in 156 candidates x 28 simulations, 1.23e+03 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# The gains as shipped, scenario by scenario and case by case (position / yaw rms, saturated
# fraction of lat/lon/col/ped, verdict; the nominal presets beyond the tuning set too):
#   simulation_1 nominal: 0.0575 m / 0.000821 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.07 m / 0.0121 rad, saturated 0/0.1/0/0 %, ok
#   simulation_1 delay: 0.057 m / 0.003 rad, saturated 0/0/0/0 %, ok
#   simulation_1 servos: 0.0571 m / 0.00191 rad, saturated 0/0/0/0 %, ok
#   simulation_1 sensors_ekf: 0.238 m / 0.0101 rad, saturated 0/0.08/0/0 %, ok
#   simulation_1 design_model: 0.056 m / 0.00082 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 0.386 m / 2.77e-05 rad, saturated 0.73/0/0/0 %, ok
#   simulation_2 loop_gain: 0.353 m / 0.000784 rad, saturated 1.1/0/0/0 %, ok
#   simulation_2 delay: 0.386 m / 0.000723 rad, saturated 0.78/0/0.12/0 %, ok
#   simulation_2 servos: 0.385 m / 9.07e-05 rad, saturated 0.77/0/0.05/0 %, ok
#   simulation_2 sensors_ekf: 0.503 m / 0.00641 rad, saturated 0.73/0.067/0/0 %, ok
#   simulation_2 design_model: 0.382 m / 2.18e-05 rad, saturated 0.78/0/0/0 %, ok
#   figure_eight_3mps nominal: 0.0277 m / 5.03e-05 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.031 m / 0.0102 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.0275 m / 0.000347 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps servos: 0.0276 m / 0.000203 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.322 m / 0.00994 rad, saturated 0/0.067/0/0 %, ok
#   figure_eight_3mps design_model: 0.0262 m / 5.03e-05 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft nominal: 0.34 m / 7.51e-07 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft loop_gain: 0.105 m / 2.33e-06 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft delay: 0.238 m / 9.07e-05 rad, saturated 0/1/0/0 %, ok
#   hover_turbulence_updraft servos: 0.224 m / 1.2e-05 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft sensors_ekf: 0.33 m / 0.0114 rad, saturated 0.025/0.2/0/0 %, ok
#   hover_turbulence_updraft design_model: 0.339 m / 6.57e-07 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.28 m / 0.0156 rad, saturated 0/0/0/0 %, ok
#   simulation_2_realistic nominal: 1.01 m / 0.00846 rad, saturated 2.5/0.83/0.47/0 %, saturated 2.5 % > 1 %
#   simulation_1_realistic_rtk nominal: 0.0807 m / 0.0131 rad, saturated 0.06/0/0/0 %, ok
#   simulation_2_realistic_rtk nominal: 0.358 m / 0.00501 rad, saturated 1.2/0/0.3/0 %, saturated 1.23 % > 1 %
#   hover nominal: 0.00923 m / 0 rad, saturated 0/0/0/0 %, ok
#   figure_eight_6mps nominal: 0.0741 m / 0.000311 rad, saturated 0/0/0/0 %, oscillation on delta_lon (0.25 Hz, amplitude 0.13, damping 0.022)
k_p_north: 0.42368793552802797    # start 0.595, searched in [0.119, 2.975]
k_p_east: 0.42368793552802797    # start 0.595, searched in [0.119, 2.975]
k_v_north: 13.330623534964223    # start 11.79, searched in [2.358, 58.94]
k_v_east: 13.330623534964223    # start 11.79, searched in [2.358, 58.94]
k_r_north: 3.883563767713124    # start 3.596, searched in [0.7193, 17.98]
k_r_east: 3.883563767713124    # start 3.596, searched in [0.7193, 17.98]
k_w_p: 18.59423885160404    # start 18.74, searched in [3.749, 93.72]
k_w_q: 18.59423885160404    # start 18.74, searched in [3.749, 93.72]
k_z: 1.070809850874146    # start 0.9775, searched in [0.2, 4.888]
k_psi: 5.371356014861238    # start 4.695, searched in [0.9391, 20]
k_yaw_rate: 11.219822802839268    # start 10.67, searched in [2.134, 50]
cross_term_weight: 0.017787124148780586    # start 0.01966, searched in [0, 1] (linear)
filter_v_natural_frequency_rad_s: 23.087757255990695    # start 21.57, searched in [5, 107.8]
filter_r_natural_frequency_rad_s: 282.92566013132466    # start 300.6, searched in [60.12, 400]
filter_psi_natural_frequency_rad_s: 120.00807959967393    # start 108.8, searched in [21.77, 200]
disturbance_observer_bandwidth_rad_s: 0.5866907054470251    # start 0.5494, searched in [0.1099, 2.747]
disturbance_compensation: true      # not the paper's law (docs/backstepping.md)
disturbance_compensation_limit_mps2: 5.0
xi_3: 0.03                          # sigma-modification of network 3 (the paper's 1e-4: no leakage; header)
max_gamma_hat: [1000, 1000, 80, 1000]   # projection: network 3 bounded (header)
heave_bias_gain: 20.0               # [N/m] the law's heave-disturbance estimate (0 in the paper)
