# Log mapping for the real TREX 550 flybarless hover flight, MATLAB form
# (../shared/data/trex550_hover.mat, the original Data_graphready.mat): variables t
# (8590 x 1), inr (8590 x 4: d_lat, d_lon, d_ped, d_col) and outr (8590 x 10: u v p q phi
# theta a b w r).  Same signals and conventions as trex550_hover_csv.yaml; outr columns
# 7-9 (synthetic flapping proxies, unclear w) and the model outputs iwo, ga are not used.
name: trex550_hover_mat
description: >-
  Align TREX 550 flybarless hover flight (PX4 sdlog2, dronefreak/system-identification-helicopter
  Data_graphready.mat), time stamps as published.
format: mat
time: {variable: t, unit: s}
signals:
  delta_lat:  {variable: inr, column: 1, unit: "1"}
  delta_lon:  {variable: inr, column: 2, unit: "1"}
  delta_ped:  {variable: inr, column: 3, unit: "1"}
  delta_col:  {variable: inr, column: 4, unit: "1"}
  v_east:     {variable: outr, column: 1, unit: m/s, frame: ned}
  v_north:    {variable: outr, column: 2, unit: m/s, frame: ned}
  roll_rate:  {variable: outr, column: 3, unit: rad/s, frame: frd}
  pitch_rate: {variable: outr, column: 4, unit: rad/s, frame: frd}
  roll:       {variable: outr, column: 5, unit: rad, frame: frd_ned}
  pitch:      {variable: outr, column: 6, unit: rad, frame: frd_ned}
  yaw_rate:   {variable: outr, column: 10, unit: rad/s, frame: frd}
