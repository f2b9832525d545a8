# Log mapping for the real TREX 550 flybarless hover flight, CSV form
# (../shared/data/trex550_hover.csv; origin and column meanings in ../shared/data/README.md
# and ../shared/reference/identification-anchors.md section 2.1).
#
# PX4 sdlog2 signals, already in SI units and in PX4's FRD body / NED earth conventions.
# y1_u and y2_v are NED velocities (LPOS.VY = east and LPOS.VX = north), not body axes.
# The sticks follow the project's signs: positive d_lat rolls right and positive d_lon
# pitches up (their cross-correlations with p and q are +0.65 and +0.85).  Columns y7 and
# y8 are synthetic (-6.8 x stick), y9 is of unclear origin: not used.  The time stamps are
# used as published ("100 Hz"); `heli check-log` finds them inconsistent with the attitude
# (see trex550_hover_timebase_csv.yaml).
name: trex550_hover_csv
description: >-
  Align TREX 550 flybarless hover flight (PX4 sdlog2, dronefreak/system-identification-helicopter
  Data_graphready.mat exported to CSV), time stamps as published.
format: csv
time: {column: t_s, unit: s}
signals:
  delta_lat:  {column: d_lat, unit: "1"}
  delta_lon:  {column: d_lon, unit: "1"}
  delta_ped:  {column: d_ped, unit: "1"}
  delta_col:  {column: d_col, unit: "1"}
  v_east:     {column: y1_u, unit: m/s, frame: ned}
  v_north:    {column: y2_v, unit: m/s, frame: ned}
  roll_rate:  {column: y3_p, unit: rad/s, frame: frd}
  pitch_rate: {column: y4_q, unit: rad/s, frame: frd}
  roll:       {column: y5_phi, unit: rad, frame: frd_ned}
  pitch:      {column: y6_theta, unit: rad, frame: frd_ned}
  yaw_rate:   {column: y10_r, unit: rad/s, frame: frd}
ignore: [y7_a_proxy, y8_b_proxy, y9_w]
