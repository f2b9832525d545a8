# Typical sensors of a small-helicopter autopilot with an RTK receiver: the suite of
# typical_small_helicopter.yaml (everything but the GNSS equal, tests/estimation/
# sensors_test.cc holds them together) with a u-blox ZED-F9P-class receiver fed RTK
# corrections from a base within about a kilometre.  The RTK variants of the realistic
# scenarios fly it (scenarios/simulation_{1,2}_realistic_rtk.yaml).  The source of every value is in the
# comment beside it; "assumed" marks values a datasheet does not give.  Loaded with
# LoadSensorOptionsFile (runtime/estimation/sensors.h); docs/estimator.md describes the
# models and the units.
name: typical_small_helicopter_rtk
description: >-
  MEMS IMU at 100 Hz, u-blox ZED-F9P-class RTK GNSS at 10 Hz with 0.11 s latency (white
  plus correlated position error, 0.01 m + 1 ppm CEP), MS5611-class barometer at 50 Hz,
  magnetometer heading at 10 Hz.
sensors:
  seed: 1
  imu:
    enabled: true
    # Rate of the samples the estimator receives: PX4's EKF2 predicts at 100 Hz from
    # the IMU's kHz output integrated over 10 ms (EKF2_PREDICT_US = 10000); the paper's
    # 0.01 s control period.
    rate_hz: 100
    gyro:
      # BMI088 data sheet: rate noise density 0.014 deg/s/sqrt(Hz) = 2.44e-4 rad/s/sqrt(Hz).
      noise_density_rad_s_sqrt_hz: 2.44e-4
      # Residual after the at-rest gyro calibration autopilots run at power-up, about
      # 0.1 deg/s (the uncalibrated zero-rate offset is +-1 deg/s in the BMI088 data sheet).
      bias_rad_s: [0.0017, -0.0012, 0.0009]
      # Assumed: ten times Kalibr's ADIS16448 example (4.0e-6 rad/s^2/sqrt(Hz),
      # github.com/ethz-asl/kalibr/wiki/yaml-formats) for a consumer MEMS part.
      bias_random_walk_rad_s2_sqrt_hz: 4.0e-5
      # Assumed: 0.1-0.3 % residual sensitivity error after calibration.
      scale_factor_error: [0.002, -0.003, 0.001]
    accel:
      # BMI088 data sheet class: about 175 ug/sqrt(Hz) = 1.72e-3 m/s^2/sqrt(Hz)
      # (ICM-20689: 100 ug/sqrt(Hz)).
      noise_density_mps2_sqrt_hz: 1.72e-3
      # Residual after a six-position calibration, a fraction of the +-20 mg (0.2 m/s^2)
      # zero-g offset of the BMI088 data sheet.
      bias_mps2: [0.05, -0.04, 0.08]
      # Assumed: ten times Kalibr's ADIS16448 example (2.0e-4 m/s^3/sqrt(Hz)).
      bias_random_walk_mps3_sqrt_hz: 2.0e-3
      # Assumed: 0.1-0.3 % residual sensitivity error after calibration.
      scale_factor_error: [-0.002, 0.001, 0.003]
  gnss:
    enabled: true
    # u-blox ZED-F9P data sheet: navigation update rate up to 20 Hz in RTK; 10 Hz, as
    # autopilots commonly configure it.
    rate_hz: 10
    # PX4 EKF2_GPS_DELAY default, 110 ms (delivered at the first sample at or after it).
    latency_s: 0.11
    # Position error = white + correlated part, whose sum is the data sheet's accuracy:
    # u-blox ZED-F9P data sheet, RTK 0.01 m + 1 ppm CEP horizontal, 0.011 m at a 1 km
    # baseline, a total sigma per axis of 0.011 / 1.1774 = 0.0093 m = hypot(0.005, 0.008);
    # vertical assumed twice, 0.019 m = hypot(0.01, 0.016).
    # Assumed: 5 mm white (carrier-phase noise and multipath), vertical twice.
    position_std_horizontal_m: 0.005
    position_std_vertical_m: 0.01
    # Assumed: the rest correlated over 5 min (the troposphere and ionosphere residual
    # between base and rover), from 0 at the first fix.
    correlated_position_std_horizontal_m: 0.008
    correlation_time_horizontal_s: 300
    correlated_position_std_vertical_m: 0.016
    correlation_time_vertical_s: 300
    # u-blox ZED-F9P data sheet: velocity accuracy 0.05 m/s (50 %); sigma = 0.05 / 0.6745.
    velocity_std_horizontal_mps: 0.07
    # Assumed: vertical velocity about 1.5 times the horizontal.
    velocity_std_vertical_mps: 0.1
  baro:
    enabled: true
    # MS5611 data sheet: 9.04 ms per conversion at OSR 4096, pressure and temperature
    # alternately: about 50 Hz.
    rate_hz: 50
    # MS5611 data sheet: RMS resolution 0.012 mbar at OSR 4096, about 0.1 m near sea level.
    noise_std_m: 0.1
    # Within the MS5611's +-1.5 mbar (about +-12 m) absolute accuracy; an altimeter zeroed
    # at take-off keeps metres of offset from the GNSS altitude.
    bias_m: 2.0
  heading:
    enabled: true
    # Assumed: 10 Hz, a magnetometer (HMC5883L: up to 75 Hz) filtered to heading.
    rate_hz: 10
    # HMC5883L data sheet: "1 to 2 degree compass heading accuracy"; 1.7 deg.
    noise_std_rad: 0.03
    # Assumed: 0.6 deg residual declination and installation error.
    bias_rad: 0.01
