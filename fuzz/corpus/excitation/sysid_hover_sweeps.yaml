# Identification flight: hover at 10 m under the PID (closed loop, as an autopilot's
# system-identification module flies it), exponential frequency sweeps on the lateral then
# the longitudinal cyclic (docs/scenarios.md#excitation).  The band 0.1-4 Hz covers the
# slow translational and attitude response and the coupled rotor-fuselage modes (roll
# 21 rad/s = 3.4 Hz, pitch 15 rad/s = 2.4 Hz, rotor time constant 0.05 s = 3.2 Hz; heli
# trim); two periods of 0.1 Hz first (Tischler), raised-cosine fades; small amplitudes so
# the helicopter stays near hover.  Log it (heli sim ... --log) and read it with
# identification/mappings/heli_sim_log.yaml: inputs delta_lat, delta_lon (the applied
# totals), the excitation in excitation_delta_lat, excitation_delta_lon.
name: sysid_hover_sweeps
description: Hover at 10 m, PID, 0.1-4 Hz sweeps of 90 s on delta_lat (5-95 s) then delta_lon (100-190 s).
duration_s: 195
parameters: zhou2017_reconstructed
initial_state:
  trim: true
reference:
  type: hover
  position_m: [0, 0, -10]
  yaw_rad: 0
excitation:
  mode: closed_loop
  delta_lat:
    - {type: sweep, start_s: 5, duration_s: 90, start_frequency_hz: 0.1, end_frequency_hz: 4.0, amplitude: 0.04,
       fade_in_s: 3, fade_out_s: 2, start_periods: 2}
  delta_lon:
    - {type: sweep, start_s: 100, duration_s: 90, start_frequency_hz: 0.1, end_frequency_hz: 4.0, amplitude: 0.04,
       fade_in_s: 3, fade_out_s: 2, start_periods: 2}
controller:
  name: pid
  gains:
    pid: {file: gains/pid.yaml}
    backstepping: {file: gains/backstepping.yaml}
    backstepping_full_weights: {file: [gains/backstepping.yaml, gains/full_weights.yaml]}
