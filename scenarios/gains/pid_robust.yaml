# Gains of pid tuned by heli tune (docs/tuning.md); layer this file on scenarios/gains/pid.yaml
# (only the tuned keys are here).  Second tuning (issue 23): from the first version of this file
# (git history), under the cost's oscillation figure and with the disturbance-rejection case
# hover_turbulence_updraft in the set; then k_pitch and k_roll raised by hand from the tuned
# 1.366 to 1.5: the tuned gains left simulation_1_realistic's lateral cyclic at the flag (0.4 Hz,
# amplitude 0.10, damping 0), where the cost's excess (A / 0.1 - 1)+ is still zero; with 1.5 no preset of
# the tuning set is flagged and every margin case below holds (figure_eight_6mps, outside the set, is).
# Produced by: heli tune scenarios/simulation_1.yaml scenarios/simulation_2.yaml scenarios/figure_eight_3mps.yaml scenarios/hover_turbulence_updraft.yaml scenarios/simulation_1_realistic.yaml scenarios/simulation_2_realistic.yaml --controller pid --set 'controller.gains.pid.file=[gains/pid.yaml,gains/pid_robust.yaml]' --evaluations 300 --yaw-weight 1 --input-rate-weight 0.1 --saturation-weight 100 --oscillation-weight 1 --max-saturated-fraction 0.01 --margin-max-saturated-fraction 0.05 --gain-range 5 --margins loop_gain,delay,servos,sensors_ekf,design_model
# J 15.8803 -> 3.01355 in 300 candidates x 26 simulations, 757 s wall.
# Margin cases (a case fails if it diverges or saturates more than 5 % of its samples):
#   loop_gain: loop gain x2 at the plant input
#   delay: +40 ms input delay
#   servos: servos typical_digital_servo
#   sensors_ekf: sensors typical_small_helicopter and the EKF
#   design_model: design model {inertia_xx: 1.15, inertia_yy: 0.85, inertia_zz: 1.1, rotor_time_constant: 0.8, lon_linkage_gain: 1.15, lat_linkage_gain: 0.85}
# These gains (k_pitch, k_roll 1.5), scenario by scenario and case by case, measured again with
# heli sim (position / yaw rms, saturated fraction of lat/lon/col/ped, verdict; the nominal
# presets beyond the tuning set too):
#   simulation_1 nominal: 0.155 m / 0.0622 rad, saturated 0/0/0/0 %, ok
#   simulation_1 loop_gain: 0.133 m / 0.0296 rad, saturated 0/0/0/0 %, ok
#   simulation_1 delay: 0.153 m / 0.0715 rad, saturated 0/0/0/0 %, ok
#   simulation_1 servos: 0.154 m / 0.0661 rad, saturated 0/0/0/0 %, ok
#   simulation_1 sensors_ekf: 0.275 m / 0.065 rad, saturated 0/0/0/0 %, ok
#   simulation_1 design_model: 0.155 m / 0.0622 rad, saturated 0/0/0/0 %, ok
#   simulation_2 nominal: 0.684 m / 0.00371 rad, saturated 0.55/0/0/0 %, ok
#   simulation_2 loop_gain: 0.608 m / 0.00177 rad, saturated 1/0/0/0 %, ok
#   simulation_2 delay: 0.686 m / 0.00683 rad, saturated 2.4/0/0.22/0 %, ok
#   simulation_2 servos: 0.684 m / 0.00536 rad, saturated 0.93/0/0/0 %, ok
#   simulation_2 sensors_ekf: 0.873 m / 0.00681 rad, saturated 0.62/0/0/0 %, ok
#   simulation_2 design_model: 0.684 m / 0.00371 rad, saturated 0.55/0/0/0 %, ok
#   figure_eight_3mps nominal: 0.129 m / 0.0419 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps loop_gain: 0.122 m / 0.0209 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps delay: 0.129 m / 0.0419 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps servos: 0.129 m / 0.0419 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps sensors_ekf: 0.354 m / 0.044 rad, saturated 0/0/0/0 %, ok
#   figure_eight_3mps design_model: 0.129 m / 0.0419 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft nominal: 0.0629 m / 1.48e-05 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft loop_gain: 0.0376 m / 1.05e-05 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft delay: 0.0641 m / 2.56e-05 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft servos: 0.0637 m / 2.03e-05 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft sensors_ekf: 0.269 m / 0.012 rad, saturated 0/0/0/0 %, ok
#   hover_turbulence_updraft design_model: 0.0629 m / 1.48e-05 rad, saturated 0/0/0/0 %, ok
#   simulation_1_realistic nominal: 0.357 m / 0.0521 rad, saturated 0/0/0/0.3 %, ok
#   simulation_2_realistic nominal: 1.23 m / 0.00591 rad, saturated 0.47/0/0.43/0 %, ok
#   simulation_1_realistic_rtk nominal: 0.238 m / 0.0505 rad, saturated 0/0/0/0.26 %, ok
#   simulation_2_realistic_rtk nominal: 0.809 m / 0.00528 rad, saturated 0.55/0/0.47/0 %, ok
#   hover nominal: 1.44e-05 m / 0 rad, saturated 0/0/0/0 %, ok
#   figure_eight_6mps nominal: 0.72 m / 0.0573 rad, saturated 0/0/0/0 %, oscillation on delta_lon (0.25 Hz, amplitude 0.15, damping 0.017)
kp_z_per_m: 1.5893302367689544    # start 1.776, searched in [0.3552, 8.879]
ki_z_per_m_s: 0.034153786986945406    # start 0.03415, searched in [0.006829, 0.1707]
kd_z_s_per_m: 0.15372654948598646    # start 0.1372, searched in [0.02744, 0.6861]
kp_x_per_m: 0.4655687091646978    # start 0.5036, searched in [0.1007, 2.518]
kp_y_per_m: 0.4655687091646978    # start 0.5036, searched in [0.1007, 2.518]
ki_x_per_m_s: 0.017919404476187978    # start 0.01654, searched in [0.003308, 0.08271]
ki_y_per_m_s: 0.017919404476187978    # start 0.01654, searched in [0.003308, 0.08271]
kd_x_s_per_m: 0.9445650024188331    # start 0.9988, searched in [0.1998, 4.994]
kd_y_s_per_m: 0.9445650024188331    # start 0.9988, searched in [0.1998, 4.994]
k_pitch_per_rad: 1.5    # tuned 1.366 (start 1.028), raised by hand: see the header
k_roll_per_rad: 1.5    # tuned 1.366 (start 1.028), raised by hand: see the header
k_pitch_rate_s_per_rad: 0.07487885679013036    # start 0.07774, searched in [0.01555, 0.3887]
k_roll_rate_s_per_rad: 0.07487885679013036    # start 0.07774, searched in [0.01555, 0.3887]
kp_yaw_per_rad: 3.7065714758738224    # start 3.461, searched in [0.6922, 17.3]
ki_yaw_per_rad_s: 0.014896736747996377    # start 0.01442, searched in [0.002883, 0.07208]
kd_yaw_s_per_rad: 0.00952353090788716    # start 0.009431, searched in [0.001886, 0.04716]
