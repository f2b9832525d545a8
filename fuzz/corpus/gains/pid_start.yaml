# Starting point of the PID tuning (normalised inputs per SI error): the suggested gains of
# controller-reconstruction.md section 7, divided by the linkage gains (0.2 rad collective,
# 0.12 rad cyclic) to act on normalised inputs; collective trim from `heli trim`.
collective_trim: 0.4136
kp_z_per_m: 0.25
ki_z_per_m_s: 0.05
kd_z_s_per_m: 0.15
kp_x_per_m: 0.17
ki_x_per_m_s: 0.017
kd_x_s_per_m: 0.33
k_pitch_per_rad: 2.5
k_pitch_rate_s_per_rad: 0.42
kp_y_per_m: 0.17
ki_y_per_m_s: 0.017
kd_y_s_per_m: 0.33
k_roll_per_rad: 2.5
k_roll_rate_s_per_rad: 0.42
kp_yaw_per_rad: 0.5
ki_yaw_per_rad_s: 0.05
kd_yaw_s_per_rad: 0.1
