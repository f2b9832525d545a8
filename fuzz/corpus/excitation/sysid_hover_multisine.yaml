# Identification flight: hover at 10 m under the PID with one Schroeder-phased multisine on
# both cyclic inputs at once (docs/scenarios.md#excitation): harmonics 2-80 of 1/20 s
# (0.1-4 Hz, 0.05 Hz resolution) dealt out alternately, delta_lat the even and delta_lon
# the odd ones, so the two inputs are orthogonal over every 20 s period and can be
# separated.  Five periods: discard the first (transient), average the other four.
name: sysid_hover_multisine
description: Hover at 10 m, PID, multisine 0.1-4 Hz on delta_lat and delta_lon together, 5 periods of 20 s from 5 s.
duration_s: 110
parameters: zhou2017_reconstructed
initial_state:
  trim: true
reference:
  type: hover
  position_m: [0, 0, -10]
  yaw_rad: 0
excitation:
  mode: closed_loop
  multisines:
    - {start_s: 5, period_s: 20, periods: 5, min_frequency_hz: 0.1, max_frequency_hz: 4.0,
       amplitude: {delta_lat: 0.04, delta_lon: 0.04}}
controller:
  name: pid
  gains:
    pid: {file: gains/pid.yaml}
    backstepping: {file: gains/backstepping.yaml}
    backstepping_full_weights: {file: [gains/backstepping.yaml, gains/full_weights.yaml]}
