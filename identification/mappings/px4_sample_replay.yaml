# Log mapping for `heli replay --estimator-only` of PX4 ULog logs as PX4 wrote them around
# 2017, such as ../shared/data/px4/sample.ulg: the IMU samples of sensor_combined (gyro
# rad/s, accelerometer m/s^2, about 250 Hz) are the rows; PX4's own attitude estimate
# (vehicle_attitude, quaternion body FRD to NED) is read beside them for the comparison.
# That log has no GNSS (vehicle_gps_position and vehicle_global_position are empty) and no
# barometer ("no barometer found"); its magnetometer is left out (a heading needs the
# declination and a tilt compensation this mapping cannot give), so the replay aids the
# EKF with the vehicle held about its start (`heli replay --hold-position-hz`).
name: px4_sample_replay
description: >-
  PX4 ULog: IMU of sensor_combined (rows) for the replay, PX4's attitude of vehicle_attitude
  for the comparison.
format: ulog
time: {topic: sensor_combined}
signals:
  roll_rate:  {topic: sensor_combined, field: "gyro_rad[0]", unit: rad/s}
  pitch_rate: {topic: sensor_combined, field: "gyro_rad[1]", unit: rad/s}
  yaw_rate:   {topic: sensor_combined, field: "gyro_rad[2]", unit: rad/s}
  accel_x:    {topic: sensor_combined, field: "accelerometer_m_s2[0]", unit: m/s^2}
  accel_y:    {topic: sensor_combined, field: "accelerometer_m_s2[1]", unit: m/s^2}
  accel_z:    {topic: sensor_combined, field: "accelerometer_m_s2[2]", unit: m/s^2}
  roll:       {topic: vehicle_attitude, quaternion: q}
  pitch:      {topic: vehicle_attitude, quaternion: q}
  yaw:        {topic: vehicle_attitude, quaternion: q}
