#include "runtime/estimation/ins_ekf.h"

#include <cmath>
#include <sstream>

#include "runtime/common/errors.h"
#include "runtime/estimation/flight_samples.h"

namespace heli {
namespace {

void Require(bool ok, const char* field, const char* what, double value) {
  if (ok) return;
  std::ostringstream s;
  s << "estimator options: " << field << ": " << what << ", got " << value;
  throw InputError(s.str());
}
#define HELI_REQUIRE_POSITIVE(o, field) Require(std::isfinite(o.field) && o.field > 0.0, #field, "must be > 0", o.field)
#define HELI_REQUIRE_NON_NEGATIVE(o, field) \
  Require(std::isfinite(o.field) && o.field >= 0.0, #field, "must be >= 0", o.field)

std::string At(const char* what, double time_s) {
  std::ostringstream s;
  s << what << " at t = " << time_s << " s";
  return s.str();
}

}  // namespace

void ValidateEstimatorOptions(const InsEkfOptions& o) {
  HELI_REQUIRE_NON_NEGATIVE(o, gravity_mps2);
  HELI_REQUIRE_NON_NEGATIVE(o, gyro_noise_density_rad_s_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, accel_noise_density_mps2_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, gyro_bias_random_walk_rad_s2_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, accel_bias_random_walk_mps3_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, baro_bias_random_walk_m_sqrt_s);
  HELI_REQUIRE_POSITIVE(o, gnss_position_std_horizontal_m);
  HELI_REQUIRE_POSITIVE(o, gnss_position_std_vertical_m);
  HELI_REQUIRE_POSITIVE(o, gnss_velocity_std_horizontal_mps);
  HELI_REQUIRE_POSITIVE(o, gnss_velocity_std_vertical_mps);
  HELI_REQUIRE_POSITIVE(o, baro_std_m);
  HELI_REQUIRE_POSITIVE(o, heading_std_rad);
  HELI_REQUIRE_POSITIVE(o, initial_tilt_std_rad);
  Require(std::isfinite(o.initial_yaw_rad), "initial_yaw_rad", "must be finite", o.initial_yaw_rad);
  HELI_REQUIRE_POSITIVE(o, initial_yaw_std_rad);
  HELI_REQUIRE_POSITIVE(o, initial_gyro_bias_std_rad_s);
  HELI_REQUIRE_POSITIVE(o, initial_accel_bias_std_mps2);
  HELI_REQUIRE_POSITIVE(o, initial_baro_bias_std_m);
  HELI_REQUIRE_POSITIVE(o, gate_gnss_position);
  HELI_REQUIRE_POSITIVE(o, gate_gnss_velocity);
  HELI_REQUIRE_POSITIVE(o, gate_baro);
  HELI_REQUIRE_POSITIVE(o, gate_heading);
  HELI_REQUIRE_POSITIVE(o, max_imu_interval_s);
  Require(o.history_length >= 2 && o.history_length <= flight::kDefaultEkfHistory, "history_length",
          "must be in [2, 64] (the steps the filter's history holds)", o.history_length);
}

#undef HELI_REQUIRE_POSITIVE
#undef HELI_REQUIRE_NON_NEGATIVE

InsEkfOptions EstimatorOptionsFor(const SensorOptions& sensors, double gravity_mps2) {
  InsEkfOptions o;
  o.gravity_mps2 = gravity_mps2;
  const ImuOptions& imu = sensors.imu;
  o.gyro_noise_density_rad_s_sqrt_hz = std::max(imu.gyro_noise_density_rad_s_sqrt_hz, 1e-5);
  o.accel_noise_density_mps2_sqrt_hz = std::max(imu.accel_noise_density_mps2_sqrt_hz, 1e-4);
  o.gyro_bias_random_walk_rad_s2_sqrt_hz = imu.gyro_bias_random_walk_rad_s2_sqrt_hz;
  o.accel_bias_random_walk_mps3_sqrt_hz = imu.accel_bias_random_walk_mps3_sqrt_hz;
  const GnssOptions& gnss = sensors.gnss;
  // A fix's whole error, white and correlated, as a receiver reports its accuracy (PX4 EKF2
  // fuses with the receiver's hAcc / vAcc): the filter does not model the correlated part.
  o.gnss_position_std_horizontal_m =
      std::max(std::hypot(gnss.position_std_horizontal_m, gnss.correlated_position_std_horizontal_m), 0.01);
  o.gnss_position_std_vertical_m =
      std::max(std::hypot(gnss.position_std_vertical_m, gnss.correlated_position_std_vertical_m), 0.01);
  o.gnss_velocity_std_horizontal_mps = std::max(gnss.velocity_std_horizontal_mps, 0.01);
  o.gnss_velocity_std_vertical_mps = std::max(gnss.velocity_std_vertical_mps, 0.01);
  o.baro_std_m = std::max(sensors.baro.noise_std_m, 0.01);
  o.heading_std_rad = std::max(sensors.heading.noise_std_rad, 0.001);
  return o;
}

EkfCovariance InitialCovariance(const InsEkfOptions& options, const Eigen::Vector3d& position_std_m,
                                const Eigen::Vector3d& velocity_std_mps, double tilt_std_rad, double yaw_std_rad) {
  return flight::InitialCovariance<double>(options, position_std_m, velocity_std_mps, tilt_std_rad, yaw_std_rad);
}

void ThrowIfEstimatorFailed(flight::Status status, const std::string& what) {
  switch (status) {
    case flight::Status::kOk: return;
    case flight::Status::kInvalidInput:
      throw InputError("estimator: " + what +
                       ": out of order (a measurement valid after the latest IMU sample, an IMU sample back in time "
                       "or after a gap longer than max_imu_interval_s, or more than 8 measurements at one step)");
    case flight::Status::kInvalidConfiguration: throw InputError("estimator: " + what + ": invalid options");
    case flight::Status::kNotPositiveDefinite:
      throw NumericalError("estimator: " + what + ": a covariance is not positive definite");
    default: throw NumericalError("estimator: " + what + ": " + flight::StatusName(status));
  }
}

InsEkf::InsEkf(const InsEkfOptions& options) {
  ValidateEstimatorOptions(options);
  filter_ = std::make_unique<flight::InsEkf<double>>(options);
}

void InsEkf::Initialize(const InsEkfInitialState& initial) {
  const flight::Status status = filter_->Initialize(initial);
  if (status == flight::Status::kInvalidInput) {
    throw InputError("estimator initial state: every value must be finite, the covariance symmetric positive definite");
  }
  ThrowIfEstimatorFailed(status, "initial state");
}

void InsEkf::Process(const Measurement& measurement, std::vector<InnovationReport>* reports) {
  flight::InnovationReports<double> out;
  const flight::Status status = ProcessMeasurement(measurement, filter_.get(), &out);
  if (reports != nullptr) reports->insert(reports->end(), out.items, out.items + out.size);
  if (!flight::Ok(status)) {
    ThrowIfEstimatorFailed(status, At(MeasurementName(measurement), TimeOfValidity(measurement)));
  }
}

}  // namespace heli
