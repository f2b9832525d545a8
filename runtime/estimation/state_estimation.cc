#include "runtime/estimation/state_estimation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "flight/angles.h"
#include "generated/frames/rotation_body_to_ned.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/estimation/flight_samples.h"

namespace heli {
namespace {

namespace st = plant::state;

constexpr EstimatorType kEstimatorTypes[] = {EstimatorType::kTruth, EstimatorType::kEkf};

// The angle of the rotation that takes the true attitude to the estimated one [rad].
double AttitudeErrorAngle(const Eigen::Vector3d& estimated, const Eigen::Vector3d& truth) {
  return Eigen::AngleAxisd(gen::frames::RotationBodyToNed(truth).transpose() *
                           gen::frames::RotationBodyToNed(estimated))
      .angle();
}

// Where the filter starts at t = 0: the true state plus the configured error, with
// standard deviations equal to the error's magnitude, at least the floors below.  (Not
// the sensors' accuracy: a filter started from a known state with the uncertainty of one
// GNSS fix jumps towards the first noisy fixes.)
constexpr double kInitialPositionStdFloor_m = 0.1;
constexpr double kInitialVelocityStdFloor_mps = 0.05;
constexpr double kInitialTiltStdFloor_rad = 0.01;
constexpr double kInitialYawStdFloor_rad = 0.02;

// `x_hat0`: the initial estimate (StateEstimation::InitialEstimate).
InsEkfInitialState InitialEkfState(const EstimationOptions& o, const InsEkfOptions& ekf, const StateVector& x_hat0) {
  const InitialEstimateError& e = o.initial_error;
  InsEkfInitialState s;
  s.time_s = 0.0;
  s.position_ned_m = x_hat0.segment<3>(st::kNorth);
  s.velocity_ned_mps = x_hat0.segment<3>(st::kVNorth);
  s.euler_rad = x_hat0.segment<3>(st::kRoll);
  const double tilt_error = std::max(std::abs(e.attitude_rad(0)), std::abs(e.attitude_rad(1)));
  s.covariance = InitialCovariance(ekf, e.position_m.cwiseAbs().cwiseMax(kInitialPositionStdFloor_m),
                                   e.velocity_mps.cwiseAbs().cwiseMax(kInitialVelocityStdFloor_mps),
                                   std::max(kInitialTiltStdFloor_rad, tilt_error),
                                   std::max(kInitialYawStdFloor_rad, std::abs(e.attitude_rad(2))));
  return s;
}

}  // namespace

const char* EstimatorTypeToString(EstimatorType type) {
  switch (type) {
    case EstimatorType::kTruth: return "truth";
    case EstimatorType::kEkf: return "ekf";
  }
  return "unknown";
}

bool StringToEstimatorType(const std::string& name, EstimatorType* type) {
  for (const EstimatorType candidate : kEstimatorTypes) {
    if (name == EstimatorTypeToString(candidate)) {
      *type = candidate;
      return true;
    }
  }
  return false;
}

std::vector<std::string> EstimatorTypeNames() {
  std::vector<std::string> names;
  for (const EstimatorType t : kEstimatorTypes) names.emplace_back(EstimatorTypeToString(t));
  return names;
}

std::string EstimatorSensorProblem(const EstimationOptions& o) {
  if (o.type == EstimatorType::kEkf && !(o.sensors.imu.enabled && o.sensors.gnss.enabled)) {
    return "ekf needs sensors.imu and sensors.gnss enabled";
  }
  return "";
}

const OptionTable& InitialEstimateErrorTable() {
  using O = InitialEstimateError;
  // Errors a filter is started with, at most: 1 km, 100 m/s, half a turn (larger finite
  // values are typing errors that would only end as a divergence at t = 0).
  static const OptionTable table = OptionTable::Of<O>(
      "initial estimate error",
      {
          Vector(&O::position_m, "position_m", "m", Between(-1e3, 1e3), "north, east, down"),
          Vector(&O::velocity_mps, "velocity_mps", "m/s", Between(-100.0, 100.0), "north, east, down"),
          Vector(&O::attitude_rad, "attitude_rad", "rad", Between(-M_PI, M_PI), "roll, pitch, yaw"),
      });
  return table;
}

const OptionTable& EstimationOptionTable() {
  using O = EstimationOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "estimator",
      {
          Choice(&O::type, "type", EnumChoices(EstimatorTypeNames(), StringToEstimatorType),
                 "what the controllers read: the true state, or the INS/GNSS EKF's estimate"),
          Section(&O::initial_error, "initial_error", InitialEstimateErrorTable,
                  "the EKF starts from the true state plus these errors"),
          Number(&O::output_time_constant_s, "output_time_constant_s", "s", Between(0.0, kMaxOutputTimeConstant_s),
                 "output stage: each update's correction reaches the controller over this time constant"),
      },
      {Check<O>("type", "the EKF needs sensors.imu and sensors.gnss enabled", EstimatorSensorProblem),
       Check<O>("type", "the EKF predicts with the IMU: no aiding sensor faster than sensors.imu.rate_hz",
                [](const O& o) -> std::string {
                  if (o.type != EstimatorType::kEkf) return "";
                  const SensorOptions& s = o.sensors;
                  const std::pair<const char*, const double*> aiding[] = {
                      {"gnss", s.gnss.enabled ? &s.gnss.rate_hz : nullptr},
                      {"baro", s.baro.enabled ? &s.baro.rate_hz : nullptr},
                      {"heading", s.heading.enabled ? &s.heading.rate_hz : nullptr}};
                  for (const auto& [name, rate] : aiding) {
                    if (rate != nullptr && *rate > s.imu.rate_hz) {
                      return std::string(
                                 "the EKF predicts with the IMU, so every aiding sensor must be sampled at "
                                 "most as fast: sensors.") +
                             name + ".rate_hz " + FormatNumber(*rate) + " Hz > sensors.imu.rate_hz " +
                             FormatNumber(s.imu.rate_hz) + " Hz";
                    }
                  }
                  return "";
                })});
  return table;
}

void ValidateEstimationOptions(const EstimationOptions& o) {
  ValidateSensorOptions(o.sensors);
  ValidateOptions(EstimationOptionTable(), o, "estimator");
}

StateEstimation::StateEstimation(const EstimationOptions& options, const ParameterVector& plant,
                                 const StateVector& initial_state, double control_period_s, int observer_substeps,
                                 flight::Precision precision)
    : options_(options),
      sensors_((ValidateEstimationOptions(options), options.sensors), plant(plant::parameter::kGravity)),
      estimate_(initial_state) {
  if (options_.type == EstimatorType::kEkf) {
    flight::StateEstimatorOptions o;
    o.ekf = EstimatorOptionsFor(options_.sensors, plant(plant::parameter::kGravity));
    ValidateEstimatorOptions(o.ekf);
    o.output_time_constant_s = options_.output_time_constant_s;
    o.observer_parameters = options_.observer_parameters ? *options_.observer_parameters : plant;
    o.control_period_s = control_period_s;
    o.observer_substeps = observer_substeps;
    o.nominal_imu_interval_s = 1.0 / options_.sensors.imu.rate_hz;
    if (precision == flight::Precision::kFloat) {
      estimator_ = std::make_unique<flight::SampledEstimatorOf<float>>(o, initial_state);
    } else {
      estimator_ = std::make_unique<flight::SampledEstimatorOf<double>>(o, initial_state);
    }
    const flight::Status status =
        estimator_->Initialize(InitialEkfState(options_, o.ekf, InitialEstimate(initial_state)));
    if (status == flight::Status::kInvalidInput) {
      throw InputError(
          "estimator initial state: every value must be finite, the covariance symmetric positive definite");
    }
    ThrowIfEstimatorFailed(status, "initial state");
  }
  sensor_columns_ = sensors_.LogColumns();
  sensor_values_.resize(sensor_columns_.size());
}

const StateVector& StateEstimation::Sample(double t, const StateVector& x, const StateVector& x_dot,
                                           const InputVector& last_command) {
  measurements_.clear();
  sensors_.Sample(t, x, x_dot, &measurements_);
  if (options_.type == EstimatorType::kTruth) {
    estimate_ = x;
    return estimate_;
  }
  Estimate(measurements_, last_command);
  // The error while dead reckoning needs the truth: here, not in Estimate (a replay has none).
  if (health_ & flight::kDeadReckoning) {
    max_dead_reckoning_position_m_ =
        std::max(max_dead_reckoning_position_m_, (estimate_.segment<3>(st::kNorth) - x.segment<3>(st::kNorth)).norm());
  }
  return estimate_;
}

const StateVector& StateEstimation::Estimate(const std::vector<Measurement>& measurements,
                                             const InputVector& last_command) {
  if (!estimator_) throw InputError("estimator: measurements need estimator.type ekf");
  reports_.clear();
  estimator_->BeginSample();
  for (const Measurement& m : measurements) Process(m);
  for (const InnovationReport& r : reports_) {
    if (r.status == UpdateStatus::kAccepted) ++accepted_;
    if (r.status == UpdateStatus::kRejectedByGate || r.status == UpdateStatus::kRejectedTooOld) ++rejected_;
  }
  estimator_->EndSample(last_command, &estimate_);
  ekf_estimate_ = estimator_->ekf_estimate();
  health_ = estimator_->health();
  test_ratios_ = estimator_->test_ratios();
  for (int bit = 0; bit < flight::kNumHealthFlags; ++bit) {
    if (health_ & (1u << bit)) ++flag_samples_[static_cast<size_t>(bit)];
  }
  return estimate_;
}

void StateEstimation::Process(const Measurement& m) {
  flight::InnovationReports<double> out;
  const flight::Status status = ProcessMeasurement(m, estimator_.get(), &out);
  reports_.insert(reports_.end(), out.items, out.items + out.size);
  if (!flight::Ok(status)) {
    ThrowIfEstimatorFailed(status,
                           std::string(MeasurementName(m)) + " at t = " + FormatNumber(TimeOfValidity(m)) + " s");
  }
}

StateVector StateEstimation::InitialEstimate(const StateVector& initial_state) const {
  StateVector x = initial_state;
  if (estimates()) {
    x.segment<3>(st::kNorth) += options_.initial_error.position_m;
    x.segment<3>(st::kVNorth) += options_.initial_error.velocity_mps;
    x.segment<3>(st::kRoll) += options_.initial_error.attitude_rad;
  }
  return x;
}

void StateEstimation::AddToMetrics(const StateVector& truth) {
  const double position = (estimate_.segment<3>(st::kNorth) - truth.segment<3>(st::kNorth)).norm();
  const double velocity = (estimate_.segment<3>(st::kVNorth) - truth.segment<3>(st::kVNorth)).norm();
  const double attitude = AttitudeErrorAngle(estimate_.segment<3>(st::kRoll), truth.segment<3>(st::kRoll));
  ++samples_;
  sum_position_ += position * position;
  sum_velocity_ += velocity * velocity;
  sum_attitude_ += attitude * attitude;
  max_position_ = std::max(max_position_, position);
  max_velocity_ = std::max(max_velocity_, velocity);
  max_attitude_ = std::max(max_attitude_, attitude);
}

EstimationErrorMetrics StateEstimation::Metrics() const {
  EstimationErrorMetrics m;
  m.samples = samples_;
  if (samples_ > 0) {
    m.rms_position_m = std::sqrt(sum_position_ / samples_);
    m.rms_velocity_mps = std::sqrt(sum_velocity_ / samples_);
    m.rms_attitude_rad = std::sqrt(sum_attitude_ / samples_);
  }
  m.max_position_m = max_position_;
  m.max_velocity_mps = max_velocity_;
  m.max_attitude_rad = max_attitude_;
  m.updates_accepted = accepted_;
  m.updates_rejected = rejected_;
  m.flag_samples = flag_samples_;
  m.resets = estimator_ ? estimator_->resets() : 0;
  m.max_dead_reckoning_position_m = max_dead_reckoning_position_m_;
  return m;
}

void StateEstimation::AddLogColumns(LogRow* row) const {
  if (!row->naming() && !sensor_values_.empty()) sensors_.LogValues(sensor_values_.data());
  AddColumns(sensors_, sensor_columns_, sensor_values_.data(), estimate_, ekf_estimate_, health_, test_ratios_, row);
}

std::vector<LogChannel> StateEstimation::LogColumns(const EstimationOptions& options) {
  std::vector<LogChannel> columns;
  LogRow row = LogRow::Naming(&columns);
  const SensorSuite sensors(options.sensors, 9.80665);  // gravity does not change the names
  const std::vector<LogChannel> sensor_columns = sensors.LogColumns();
  const std::vector<double> values(sensor_columns.size(), 0.0);
  AddColumns(sensors, sensor_columns, values.data(), StateVector::Zero(), InsEkfEstimate{}, flight::kHealthy,
             Eigen::Vector4d::Zero(), &row);
  return columns;
}

void StateEstimation::AddColumns(const SensorSuite& sensors, const std::vector<LogChannel>& sensor_columns,
                                 const double* sensor_values, const StateVector& estimate,
                                 const InsEkfEstimate& ekf_estimate, flight::HealthFlags health,
                                 const Eigen::Vector4d& test_ratios, LogRow* row) {
  for (size_t i = 0; i < sensor_columns.size(); ++i) {
    row->Add(sensor_columns[i].name, sensor_columns[i].unit, sensor_values[i]);
  }
  for (int i = 0; i < kNumStates; ++i) {
    row->Add(std::string("est_") + plant::state::kInfo[i].name, plant::state::kInfo[i].unit, estimate(i));
  }
  const char* const axes[3] = {"x", "y", "z"};
  const Eigen::Vector3d gyro_bias = sensors.gyro_bias_rad_s(), accel_bias = sensors.accel_bias_mps2();
  for (int i = 0; i < 3; ++i)
    row->Add(std::string("est_gyro_bias_") + axes[i], "rad/s", ekf_estimate.gyro_bias_rad_s(i));
  for (int i = 0; i < 3; ++i) {
    row->Add(std::string("est_accel_bias_") + axes[i], "m/s^2", ekf_estimate.accel_bias_mps2(i));
  }
  for (int i = 0; i < 3; ++i) row->Add(std::string("true_gyro_bias_") + axes[i], "rad/s", gyro_bias(i));
  for (int i = 0; i < 3; ++i) row->Add(std::string("true_accel_bias_") + axes[i], "m/s^2", accel_bias(i));
  // The estimator's health (PX4's estimator_status): flags, 1-sigma, test ratios.
  row->Add("est_health_flags", "", static_cast<double>(health));
  const char* const ned[3] = {"north", "east", "down"};
  const char* const euler[3] = {"roll", "pitch", "yaw"};
  auto sigma = [](double variance) { return std::sqrt(std::max(variance, 0.0)); };
  for (int i = 0; i < 3; ++i) row->Add(std::string("est_std_") + ned[i], "m", sigma(ekf_estimate.covariance(i, i)));
  for (int i = 0; i < 3; ++i) {
    row->Add(std::string("est_std_v_") + ned[i], "m/s", sigma(ekf_estimate.covariance(3 + i, 3 + i)));
  }
  for (int i = 0; i < 3; ++i) {
    row->Add(std::string("est_std_") + euler[i], "rad", sigma(ekf_estimate.euler_covariance(i, i)));
  }
  const char* const aiding[flight::kNumAidingKinds] = {"gnss_position", "gnss_velocity", "baro", "heading"};
  for (int i = 0; i < flight::kNumAidingKinds; ++i)
    row->Add(std::string("test_ratio_") + aiding[i], "1", test_ratios(i));
}

}  // namespace heli
