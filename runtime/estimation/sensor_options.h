// The options of the simulated sensors (runtime/estimation/sensors.h), each field declared
// once in its OptionTable (runtime/common/option_table.h): key, unit, range, text.  Every
// sensor is off by default; an enabled sensor with zero noise is ideal.  The bounds are
// physical: above them no sensor of a small helicopter's autopilot reads (a noise density
// of 1e300 is a typing error, not a sensor), docs/estimator.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "runtime/common/option_table.h"

namespace heli {

// Rate gyro and accelerometer.  Each sample is
//   measured = (1 + scale_factor_error) * true + bias + bias_walk(t) + white noise,
// per axis, with white noise of standard deviation density * sqrt(rate_hz) (the density
// of a sample averaged over its interval) and bias_walk a random walk from 0 whose
// increments over dt have standard deviation random_walk * sqrt(dt).
struct ImuOptions {
  bool enabled = false;
  double rate_hz = 100.0;
  double gyro_noise_density_rad_s_sqrt_hz = 0.0;
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  double gyro_bias_random_walk_rad_s2_sqrt_hz = 0.0;
  Eigen::Vector3d gyro_scale_factor_error = Eigen::Vector3d::Zero();
  double accel_noise_density_mps2_sqrt_hz = 0.0;
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  double accel_bias_random_walk_mps3_sqrt_hz = 0.0;
  Eigen::Vector3d accel_scale_factor_error = Eigen::Vector3d::Zero();
};

// GNSS position and velocity (NED).  A fix taken at t is delivered at t + latency_s (at
// the first Sample call at or after it) and carries t as its time of validity.  The
// position error of a fix is white noise plus a correlated part, per axis a first-order
// Gauss-Markov process of stationary standard deviation sigma and correlation time tau,
// b_{k+1} = phi b_k + sigma sqrt(1 - phi^2) w_k with phi = exp(-dt / tau) over the dt between
// fixes (exact: variance sigma^2 (1 - exp(-2 t / tau)) from 0, autocorrelation exp(-|lag| / tau)),
// zero at the first fix: the error that matters in the local frame whose origin the first fix
// sets.  Standalone receivers' errors are mostly the correlated part (ionosphere, orbit and
// clock residuals), RTK's centimetres.  docs/estimator.md.
struct GnssOptions {
  bool enabled = false;
  double rate_hz = 10.0;
  double latency_s = 0.0;
  double position_std_horizontal_m = 0.0;  // white noise, north and east, each
  double position_std_vertical_m = 0.0;
  double correlated_position_std_horizontal_m = 0.0;  // Gauss-Markov part, north and east, each
  double correlated_position_std_vertical_m = 0.0;
  double correlation_time_horizontal_s = 0.0;  // 0: none (needs > 0 with a correlated part)
  double correlation_time_vertical_s = 0.0;
  double velocity_std_horizontal_mps = 0.0;
  double velocity_std_vertical_mps = 0.0;

  bool correlated() const {
    return correlated_position_std_horizontal_m > 0.0 || correlated_position_std_vertical_m > 0.0;
  }
};

// Barometric altitude (positive up, zero at the NED origin) = -down + bias + noise.
struct BaroOptions {
  bool enabled = false;
  double rate_hz = 50.0;
  double noise_std_m = 0.0;
  double bias_m = 0.0;
};

// Heading (a magnetometer heading with the declination removed) = yaw + bias + noise,
// wrapped to (-pi, pi].
struct HeadingOptions {
  bool enabled = false;
  double rate_hz = 10.0;
  double noise_std_rad = 0.0;
  double bias_rad = 0.0;
};

// Faults injected into what the sensors deliver (what a flight computer's drivers would
// hand it), to test the flight library's handling of them (docs/flight.md, "Faults").
// Each is off at its default (a zero duration or count).  The noise streams draw as
// without faults, so that a fault changes nothing but itself.
struct SensorFaultOptions {
  // GNSS fixes taken in [start, start + duration) are never delivered.
  double gnss_outage_start_s = 0.0;
  double gnss_outage_duration_s = 0.0;
  // The first imu_dropout_samples IMU samples at or after the start are not delivered.
  double imu_dropout_start_s = 0.0;
  int imu_dropout_samples = 0;
  // From the start, this many IMU samples read NaN (gyro) and +infinity (accelerometer).
  double imu_not_finite_start_s = 0.0;
  int imu_not_finite_samples = 0;
  // From the start, this many GNSS fixes read NaN (position) and +infinity (velocity).
  double gnss_not_finite_start_s = 0.0;
  int gnss_not_finite_fixes = 0;
  // GNSS fixes taken in [start, start + duration) are off by gnss_jump_m (NED).
  double gnss_jump_start_s = 0.0;
  double gnss_jump_duration_s = 0.0;
  Eigen::Vector3d gnss_jump_m = Eigen::Vector3d::Zero();
};

struct SensorOptions {
  std::uint32_t seed = 1;
  ImuOptions imu;
  GnssOptions gnss;
  BaroOptions baro;
  HeadingOptions heading;
  SensorFaultOptions faults;
};

// The tables: sensors (seed, imu, gnss, baro, heading) and each sensor's.
const OptionTable& SensorOptionTable();
const OptionTable& ImuOptionTable();
const OptionTable& GyroOptionTable();   // imu.gyro.* (fields of ImuOptions)
const OptionTable& AccelOptionTable();  // imu.accel.*
const OptionTable& GnssOptionTable();
const OptionTable& BaroOptionTable();
const OptionTable& HeadingOptionTable();
const OptionTable& SensorFaultOptionTable();

// Throws InputError naming the field ("sensors.imu.rate_hz: must be > 0, got 0") for a
// value outside its declared range (disabled sensors too: a bad value is a mistake
// wherever it is).
void ValidateSensorOptions(const SensorOptions& options);

}  // namespace heli
