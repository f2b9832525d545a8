// Simulated sensors of a small-helicopter autopilot: an IMU (rate gyro and accelerometer),
// GNSS position (white plus Gauss-Markov error) and velocity with latency, a barometric
// altimeter and a heading sensor, computed from the true plant state and its derivative.
//
// One seed per suite; every noise source draws from its own stream (seeded from the
// suite's seed and the source), so that enabling, disabling or retuning one sensor does
// not change another's noise.  Deterministic bit for bit.  Every sensor is off by
// default; an enabled sensor with zero noise is ideal.  docs/estimator.md gives the
// models and the sources of the typical values.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "flight/sample_time.h"
#include "runtime/common/log_row.h"
#include "runtime/estimation/sensor_options.h"
#include "runtime/model/plant_types.h"

namespace heli {

// Measurements.  `time_s` is the time of validity (the instant the quantity was true).
struct ImuMeasurement {
  double time_s = 0.0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();  // body rates p, q, r
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // specific force, body axes
};
struct GnssMeasurement {
  double time_s = 0.0;
  double delivery_time_s = 0.0;  // time_s + latency (rounded up to a Sample call)
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
};
struct BaroMeasurement {
  double time_s = 0.0;
  double altitude_m = 0.0;
};
struct HeadingMeasurement {
  double time_s = 0.0;
  double heading_rad = 0.0;
};
using Measurement = std::variant<ImuMeasurement, GnssMeasurement, BaroMeasurement, HeadingMeasurement>;

double TimeOfValidity(const Measurement& measurement);

// Two sample times closer than this are the same instant (flight/sample_time.h).
using flight::SampleTimeTolerance;

// Specific force at the centre of gravity in body axes, f = R^T (v_dot - g e_z) [m/s^2]:
// about (0, 0, -g) level at rest (derivation/models/kinematics.py's convention).
Eigen::Vector3d SpecificForce(const StateVector& x, const StateVector& x_dot, double gravity_mps2);

class SensorSuite {
 public:
  // `gravity_mps2`: the plant's, so that the accelerometer reads what the plant does.
  // Throws InputError on invalid options.
  SensorSuite(const SensorOptions& options, double gravity_mps2);

  // Called at every control step with increasing t, the true state x and its derivative.
  // Appends to `out` (not cleared) what is due, in this order: the IMU sample, the baro
  // and heading measurements valid at t, then the GNSS fixes whose latency has elapsed
  // (each with its time of validity), with options.faults applied.  A sensor emits when its own clock is due, at most
  // once per call, valid at t; a rate faster than the calls is an InputError.
  void Sample(double t, const StateVector& x, const StateVector& x_dot, std::vector<Measurement>* out);

  const SensorOptions& options() const { return options_; }

  // The true sensor errors now (constant bias plus random walk), for tests and logs.
  Eigen::Vector3d gyro_bias_rad_s() const { return options_.imu.gyro_bias_rad_s + gyro_walk_; }
  Eigen::Vector3d accel_bias_mps2() const { return options_.imu.accel_bias_mps2 + accel_walk_; }
  // The correlated (Gauss-Markov) part of the last fix's position error, NED [m].
  const Eigen::Vector3d& gnss_correlated_error_m() const { return gnss_correlated_error_; }

  // Log columns: the enabled sensors' latest measurements (held between samples; NaN
  // before the first delivery), then the true specific force at the last Sample:
  //   gyro_x/y/z [rad/s], accel_x/y/z [m/s^2], gnss_north/east/down [m],
  //   gnss_v_north/east/down [m/s], gnss_time [s] (the fix's time of validity),
  //   baro_altitude [m], heading [rad],
  //   specific_force_x/y/z [m/s^2].
  std::vector<LogChannel> LogColumns() const;
  // Values of LogColumns(), same order, into values[0 .. LogColumns().size()).
  void LogValues(double* values) const;

 private:
  // A sensor's sample clock: due at start + k / rate.
  struct Clock {
    double rate_hz = 1.0;
    bool started = false;
    double start_s = 0.0;
    long long count = 0;
    bool Due(double t, const char* key);
  };
  // An independent normal stream.
  struct Stream {
    explicit Stream(std::uint64_t seed, std::uint64_t source);
    double Next() { return normal(engine); }
    Eigen::Vector3d Next3();
    std::mt19937_64 engine;
    std::normal_distribution<double> normal{0.0, 1.0};
  };

  // The Gauss-Markov position error at a fix taken at t (from the previous fix's).
  void AdvanceGnssCorrelatedError(double t);

  SensorOptions options_;
  double gravity_mps2_;
  bool have_time_ = false;
  double last_time_s_ = 0.0;

  Clock imu_clock_, gnss_clock_, baro_clock_, heading_clock_;
  Stream gyro_noise_, gyro_walk_noise_, accel_noise_, accel_walk_noise_;
  Stream gnss_position_noise_, gnss_velocity_noise_, baro_noise_, heading_noise_, gnss_correlated_noise_;
  Eigen::Vector3d gyro_walk_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_walk_ = Eigen::Vector3d::Zero();
  double last_imu_s_ = 0.0;
  Eigen::Vector3d gnss_correlated_error_ = Eigen::Vector3d::Zero();
  bool have_gnss_fix_ = false;
  double last_gnss_fix_s_ = 0.0;
  std::vector<GnssMeasurement> pending_gnss_;  // taken, not yet delivered (oldest first)
  // Samples the faults (options_.faults) dropped or corrupted so far.
  int imu_dropped_ = 0, imu_corrupted_ = 0, gnss_corrupted_ = 0;

  // Latest values for the log.
  ImuMeasurement last_imu_;
  GnssMeasurement last_gnss_;
  BaroMeasurement last_baro_;
  HeadingMeasurement last_heading_;
  bool have_imu_ = false, have_gnss_ = false, have_baro_ = false, have_heading_ = false;
  Eigen::Vector3d last_specific_force_ = Eigen::Vector3d::Zero();
};

}  // namespace heli
