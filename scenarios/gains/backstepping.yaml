# Adaptive backstepping gains (controller-reconstruction.md section 6, SUGGESTED values:
# the paper's Table 3 did not survive) and the paper's adaptive constants of simulation 1
# (Sect. 5.1).  Units: docs/backstepping.md lists each key's unit; SI throughout.
# Design-model physics (inertias, hub, flapping, yaw channel) come from the scenario's
# parameter set, never the true mass.
k_p_north: 1.0                 # K_P [1/s]
k_p_east: 1.0
k_v_north: 15.0                # K_V [N*s/m]
k_v_east: 15.0
k_r_north: 5.0                 # K_R [1/s]
k_r_east: 5.0
k_w_p: 40.0                    # K_omega [1/s]
k_w_q: 40.0
k_z: 1.5                       # heave double pole at -k_z [1/s]
k_psi: 2.0                     # [1/s]
k_yaw_rate: 8.0                # k_r [1/s]
cross_term_weight: 0.05        # k_c of the T_int V_e cross term (reference 4.7): 1 = full term limit-cycles
                               # with the flapping lag (docs/backstepping.md)
epsilon_1: 0.75                # Sect. 5.1
epsilon_2: 1.0
epsilon_3: 1.0
epsilon_4: 5.0
zeta_1: 200.0                  # Sect. 5.1 [1/s]
zeta_2: 200.0
zeta_3: 100.0
zeta_4: 100.0
xi_1: 0.005                    # Sect. 5.1
xi_2: 0.5
xi_3: 0.0001
xi_4: 0.5
mass_gain: 10.0                # gamma [kg^2/(N*m)]
mass_leakage: 0.005            # eta, Sect. 5.1
heave_bias_gain: 0.0           # not in the paper: heave-disturbance estimator gain [N/m]; 0 = the paper
disturbance_observer_bandwidth_rad_s: 2.0   # velocity disturbance observer [rad/s]: the model source, and
                                            # disturbance_compensation (off here: the paper's law)
initial_mass_estimate_kg: 0.5  # Sect. 5.1
min_mass_estimate_kg: 0.2      # guard: projection keeps m_hat in [min, max]
max_mass_estimate_kg: 30.0
initial_gamma_hat: [0, 0, 0, 0]
max_gamma_hat: [1000, 1000, 1000, 1000]   # guard: projection keeps each Gamma_hat_i in [0, max]
rbf_1_centres: [-6, -4, -2, 0, 2, 4, 6]          # H_1(v_north, v_east) [m/s]
rbf_1_width: 3.0
rbf_2_centres: [-1.5, -1, -0.5, 0, 0.5, 1, 1.5]  # H_2(p, q) [rad/s]
rbf_2_width: 1.0
rbf_3_centres: [-3, -2, -1, 0, 1, 2, 3]          # H_3(v_down, v_down - ref) [m/s]
rbf_3_width: 2.0
rbf_4_centres: [-2, -1, 0, 1, 2]                  # H_4(r) [rad/s]
rbf_4_width: 1.0
min_thrust_direction_cosine: 0.26   # guard: R33 >= cos(75 deg)
min_thrust_fraction: 0.3            # guard: T_int >= 0.3 m_hat g
filter_v_natural_frequency_rad_s: 40.0    # CF1 on alpha_V
filter_v_damping: 0.9
filter_v_magnitude_limit: 0.5             # |R13|, |R23|
filter_v_rate_limit_per_s: 2.0
filter_r_natural_frequency_rad_s: 120.0   # CF2 on alpha_R
filter_r_damping: 0.9
filter_r_magnitude_limit_rad_s: 3.0       # |p_c|, |q_c|
filter_r_rate_limit_rad_s2: 100.0
filter_psi_natural_frequency_rad_s: 40.0  # CF3 on alpha_psi
filter_psi_damping: 0.9
filter_psi_magnitude_limit_rad_s: 3.0
filter_psi_rate_limit_rad_s2: 100.0
