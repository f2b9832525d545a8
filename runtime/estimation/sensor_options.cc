#include "runtime/estimation/sensor_options.h"

#include <cmath>

namespace heli {
namespace {

// Bounds that keep one bad number from exhausting memory or time: the GNSS fixes waiting
// out their latency are kept in memory (latency x rate of them), and every rate is a
// number of samples per control step at most.
constexpr double kMaxSensorRate_hz = 1.0e4;
constexpr double kMaxLatency_s = 10.0;
// A correlation time beyond a day is a constant bias for any flight.
constexpr double kMaxCorrelationTime_s = 86400.0;
// Physical bounds, an order of magnitude or more above the worst sensor a small
// helicopter flies (docs/estimator.md): consumer MEMS gyros are about 1e-4..1e-2
// rad/s/sqrt(Hz), accelerometers 1e-4..1e-2 m/s^2/sqrt(Hz); a standalone GNSS receiver's
// position noise is metres, its velocity noise tenths of m/s.
constexpr double kMaxGyroNoiseDensity = 1.0;    // rad/s/sqrt(Hz)
constexpr double kMaxGyroBias = 1.0;            // rad/s (57 deg/s)
constexpr double kMaxGyroBiasWalk = 1.0;        // rad/s^2/sqrt(Hz)
constexpr double kMaxAccelNoiseDensity = 10.0;  // m/s^2/sqrt(Hz)
constexpr double kMaxAccelBias = 10.0;          // m/s^2 (1 g)
constexpr double kMaxAccelBiasWalk = 10.0;      // m/s^3/sqrt(Hz)
constexpr double kMaxScaleFactorError = 1.0;    // 100 %
constexpr double kMaxGnssPositionStd_m = 100.0;
constexpr double kMaxGnssVelocityStd_mps = 10.0;
constexpr double kMaxBaroNoise_m = 100.0;
constexpr double kMaxBaroBias_m = 1000.0;
constexpr double kMaxHeadingError_rad = M_PI;

OptionRange Rate() { return Above(0.0).AtMost(kMaxSensorRate_hz); }

}  // namespace

const OptionTable& GyroOptionTable() {
  using O = ImuOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "rate gyro",
      {
          Number(&O::gyro_noise_density_rad_s_sqrt_hz, "noise_density_rad_s_sqrt_hz", "rad/s/sqrt(Hz)",
                 Between(0.0, kMaxGyroNoiseDensity), "white noise density (angle random walk)"),
          Vector(&O::gyro_bias_rad_s, "bias_rad_s", "rad/s", Between(-kMaxGyroBias, kMaxGyroBias),
                 "constant bias, body axes"),
          Number(&O::gyro_bias_random_walk_rad_s2_sqrt_hz, "bias_random_walk_rad_s2_sqrt_hz", "rad/s^2/sqrt(Hz)",
                 Between(0.0, kMaxGyroBiasWalk), "bias random walk (rate random walk)"),
          Vector(&O::gyro_scale_factor_error, "scale_factor_error", "", Above(-1.0).AtMost(kMaxScaleFactorError),
                 "scale-factor error per axis (0.01: reads 1 % high)"),
      });
  return table;
}

const OptionTable& AccelOptionTable() {
  using O = ImuOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "accelerometer", {
                           Number(&O::accel_noise_density_mps2_sqrt_hz, "noise_density_mps2_sqrt_hz", "m/s^2/sqrt(Hz)",
                                  Between(0.0, kMaxAccelNoiseDensity), "white noise density (velocity random walk)"),
                           Vector(&O::accel_bias_mps2, "bias_mps2", "m/s^2", Between(-kMaxAccelBias, kMaxAccelBias),
                                  "constant bias, body axes"),
                           Number(&O::accel_bias_random_walk_mps3_sqrt_hz, "bias_random_walk_mps3_sqrt_hz",
                                  "m/s^3/sqrt(Hz)", Between(0.0, kMaxAccelBiasWalk), "bias random walk"),
                           Vector(&O::accel_scale_factor_error, "scale_factor_error", "",
                                  Above(-1.0).AtMost(kMaxScaleFactorError), "scale-factor error per axis"),
                       });
  return table;
}

const OptionTable& ImuOptionTable() {
  using O = ImuOptions;
  static const OptionTable table =
      OptionTable::Of<O>("IMU", {
                                    Flag(&O::enabled, "enabled", "simulate the IMU").Required(),
                                    Number(&O::rate_hz, "rate_hz", "Hz", Rate(), "sample rate"),
                                    Group<O>("gyro", GyroOptionTable, "rate gyro"),
                                    Group<O>("accel", AccelOptionTable, "accelerometer"),
                                });
  return table;
}

const OptionTable& GnssOptionTable() {
  using O = GnssOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "GNSS receiver",
      {
          Flag(&O::enabled, "enabled", "simulate the receiver").Required(),
          Number(&O::rate_hz, "rate_hz", "Hz", Rate(), "fix rate"),
          Number(&O::latency_s, "latency_s", "s", Between(0.0, kMaxLatency_s),
                 "delay from a fix's time of validity to its delivery"),
          Number(&O::position_std_horizontal_m, "position_std_horizontal_m", "m", Between(0.0, kMaxGnssPositionStd_m),
                 "white position noise, north and east each (1 sigma)"),
          Number(&O::position_std_vertical_m, "position_std_vertical_m", "m", Between(0.0, kMaxGnssPositionStd_m),
                 "white position noise, down (1 sigma)"),
          Number(&O::correlated_position_std_horizontal_m, "correlated_position_std_horizontal_m", "m",
                 Between(0.0, kMaxGnssPositionStd_m),
                 "Gauss-Markov position error, north and east each (stationary 1 sigma; 0 at the first fix)"),
          Number(&O::correlated_position_std_vertical_m, "correlated_position_std_vertical_m", "m",
                 Between(0.0, kMaxGnssPositionStd_m), "Gauss-Markov position error, down (stationary 1 sigma)"),
          Number(&O::correlation_time_horizontal_s, "correlation_time_horizontal_s", "s",
                 Above(0.0).AtMost(kMaxCorrelationTime_s).OrZero("no correlated part"),
                 "correlation time of the horizontal Gauss-Markov error"),
          Number(&O::correlation_time_vertical_s, "correlation_time_vertical_s", "s",
                 Above(0.0).AtMost(kMaxCorrelationTime_s).OrZero("no correlated part"),
                 "correlation time of the vertical Gauss-Markov error"),
          Number(&O::velocity_std_horizontal_mps, "velocity_std_horizontal_mps", "m/s",
                 Between(0.0, kMaxGnssVelocityStd_mps), "velocity noise, north and east each (1 sigma)"),
          Number(&O::velocity_std_vertical_mps, "velocity_std_vertical_mps", "m/s",
                 Between(0.0, kMaxGnssVelocityStd_mps), "velocity noise, down (1 sigma)"),
      },
      {
          Check<O>("correlation_time_horizontal_s", "a horizontal correlated error needs its correlation time > 0",
                   [](const O& g) -> std::string {
                     return g.correlated_position_std_horizontal_m > 0.0 && !(g.correlation_time_horizontal_s > 0.0)
                                ? "must be > 0 with correlated_position_std_horizontal_m > 0"
                                : "";
                   }),
          Check<O>("correlation_time_vertical_s", "a vertical correlated error needs its correlation time > 0",
                   [](const O& g) -> std::string {
                     return g.correlated_position_std_vertical_m > 0.0 && !(g.correlation_time_vertical_s > 0.0)
                                ? "must be > 0 with correlated_position_std_vertical_m > 0"
                                : "";
                   }),
      });
  return table;
}

const OptionTable& BaroOptionTable() {
  using O = BaroOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "barometric altimeter",
      {
          Flag(&O::enabled, "enabled", "simulate the altimeter").Required(),
          Number(&O::rate_hz, "rate_hz", "Hz", Rate(), "sample rate"),
          Number(&O::noise_std_m, "noise_std_m", "m", Between(0.0, kMaxBaroNoise_m), "white noise (1 sigma)"),
          Number(&O::bias_m, "bias_m", "m", Between(-kMaxBaroBias_m, kMaxBaroBias_m), "constant bias"),
      });
  return table;
}

const OptionTable& HeadingOptionTable() {
  using O = HeadingOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "heading sensor",
      {
          Flag(&O::enabled, "enabled", "simulate the heading sensor").Required(),
          Number(&O::rate_hz, "rate_hz", "Hz", Rate(), "sample rate"),
          Number(&O::noise_std_rad, "noise_std_rad", "rad", Between(0.0, kMaxHeadingError_rad),
                 "white noise (1 sigma)"),
          Number(&O::bias_rad, "bias_rad", "rad", Between(-kMaxHeadingError_rad, kMaxHeadingError_rad),
                 "constant bias (an uncorrected declination)"),
      });
  return table;
}

const OptionTable& SensorFaultOptionTable() {
  using O = SensorFaultOptions;
  // A fault within a day of flight, counts of at most a million samples.
  const OptionRange time = Between(0.0, kMaxCorrelationTime_s);
  const OptionRange count = Between(0, 1000000);
  static const OptionTable table = OptionTable::Of<O>(
      "sensor faults",
      {
          Number(&O::gnss_outage_start_s, "gnss_outage_start_s", "s", time, "start of a GNSS outage"),
          Number(&O::gnss_outage_duration_s, "gnss_outage_duration_s", "s", time,
                 "GNSS outage: fixes taken in it are not delivered (0: none)"),
          Number(&O::imu_dropout_start_s, "imu_dropout_start_s", "s", time, "start of an IMU dropout"),
          Integer(&O::imu_dropout_samples, "imu_dropout_samples", count,
                  "IMU samples not delivered from the start (0: none)"),
          Number(&O::imu_not_finite_start_s, "imu_not_finite_start_s", "s", time, "first non-finite IMU sample"),
          Integer(&O::imu_not_finite_samples, "imu_not_finite_samples", count,
                  "IMU samples reading NaN gyro and infinite accelerometer (0: none)"),
          Number(&O::gnss_not_finite_start_s, "gnss_not_finite_start_s", "s", time, "first non-finite GNSS fix"),
          Integer(&O::gnss_not_finite_fixes, "gnss_not_finite_fixes", count,
                  "GNSS fixes reading NaN position and infinite velocity (0: none)"),
          Number(&O::gnss_jump_start_s, "gnss_jump_start_s", "s", time, "start of a GNSS position jump"),
          Number(&O::gnss_jump_duration_s, "gnss_jump_duration_s", "s", time,
                 "GNSS jump: fixes taken in it are off by gnss_jump_m (0: none)"),
          Vector(&O::gnss_jump_m, "gnss_jump_m", "m", Between(-1e4, 1e4), "the jump, north, east, down"),
      });
  return table;
}

const OptionTable& SensorOptionTable() {
  using O = SensorOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "sensors",
      {
          Integer(&O::seed, "seed", Between(0, 2147483647), "seed of every noise stream"),
          Section(&O::imu, "imu", ImuOptionTable, "rate gyro and accelerometer"),
          Section(&O::gnss, "gnss", GnssOptionTable, "GNSS position and velocity"),
          Section(&O::baro, "baro", BaroOptionTable, "barometric altitude"),
          Section(&O::heading, "heading", HeadingOptionTable, "magnetometer heading"),
          Section(&O::faults, "faults", SensorFaultOptionTable, "faults injected into the delivered samples"),
      });
  return table;
}

void ValidateSensorOptions(const SensorOptions& options) { ValidateOptions(SensorOptionTable(), options, "sensors"); }

}  // namespace heli
