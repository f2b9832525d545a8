# Log mapping for PX4 ULog logs (format: ulog) as PX4 wrote them around 2017, such as
# ../shared/data/px4/sample.ulg: the IMU's gyro and accelerometer samples of
# sensor_combined (about 250 Hz) are the time base; the attitude estimate of
# vehicle_attitude (quaternion q, body FRD to NED, about 83 Hz) is interpolated onto it
# as a quaternion and turned into Z-Y-X Euler angles.  PX4 logs in SI units and in the
# project's axes (FRD body, NED), so no frame or sign is needed.
#
# Velocity is not mapped: in sample.ulg vehicle_local_position has no horizontal velocity
# (v_xy_valid is 0 throughout, vx = vy = 0: no GPS), and a velocity of 0 while the vehicle
# is carried about would make the accelerometers look wrong.  For a log with a valid local
# position, add
#   v_north: {topic: vehicle_local_position, field: vx, unit: m/s}
#   v_east:  {topic: vehicle_local_position, field: vy, unit: m/s}
#   v_down:  {topic: vehicle_local_position, field: vz, unit: m/s}
# Newer PX4 versions (v1.10 on) log the rates also in vehicle_angular_velocity (xyz[3])
# and the IMUs one by one in sensor_accel and sensor_gyro (x, y, z; `instance:` picks one).
name: px4_sample
description: >-
  PX4 ULog: gyro and accelerometer of sensor_combined (time base), attitude quaternion of
  vehicle_attitude.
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
