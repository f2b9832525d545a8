# PID baseline gains (normalised input per SI error), tuned once and frozen.
# Produced by: heli tune-pid scenarios/simulation_1.yaml --set 'events=[]' --set 'controller.gains.pid.file=gains/pid_start.yaml' --evaluations 800 --input-rate-weight 0.10 --gain-range 5.000
# Method: Nelder-Mead on log-gains, cost = rms position error [m] + 1.00 x rms yaw error [rad] + 0.10 x rms input rate [1/s] (docs/pid-baseline.md).
# Cost 1.622767 -> 0.178801 in 800 simulations.
collective_trim: 0.4136    # collective feedforward [1]
kp_z_per_m: 0.9362256348270266    # heave proportional
ki_z_per_m_s: 0.016172043568217106    # heave integral
kd_z_s_per_m: 0.06458349625997632    # heave derivative
kp_x_per_m: 0.6140205957187427    # longitudinal proportional
ki_x_per_m_s: 0.006876837331144803    # longitudinal integral
kd_x_s_per_m: 1.648513353694424    # longitudinal derivative
k_pitch_per_rad: 0.503927371349312    # pitch attitude damping
k_pitch_rate_s_per_rad: 0.08753155743546036    # pitch rate damping
kp_y_per_m: 0.6140205957187427    # lateral proportional
ki_y_per_m_s: 0.006876837331144803    # lateral integral
kd_y_s_per_m: 1.648513353694424    # lateral derivative
k_roll_per_rad: 0.503927371349312    # roll attitude damping
k_roll_rate_s_per_rad: 0.08753155743546036    # roll rate damping
kp_yaw_per_rad: 2.4974077212081736    # heading proportional
ki_yaw_per_rad_s: 0.03423444076635559    # heading integral
kd_yaw_s_per_rad: 0.02054729386458654    # heading derivative
