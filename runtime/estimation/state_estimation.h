// What a controller reads in the closed loop: the truth, or the sensors through the flight
// library's state estimator (flight/estimation/state_estimator.h: the INS/GNSS EKF with its output
// stage and the rotor states from the model observer), in double or float
// (simulation.flight.precision).  The simulator calls Sample once per control step; the
// controller's state is the estimate at that sample, held over the period.
//
// With `estimator.type: truth` and every sensor off nothing here runs, and a run is
// bit for bit what it was before sensors existed.  With sensors on and the truth
// estimator, the sensors are simulated and logged but the controller still reads the
// truth (a way to produce realistic logs for identification without the estimator's
// errors in the loop).  docs/estimator.md, docs/scenarios.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flight/control/controller_types.h"
#include "flight/estimation/state_estimator.h"
#include "runtime/common/log_row.h"
#include "runtime/common/option_table.h"
#include "runtime/estimation/ins_ekf.h"
#include "runtime/estimation/sensors.h"
#include "runtime/model/plant_types.h"

namespace heli {

// What the controller reads (`estimator.type`).
enum class EstimatorType { kTruth, kEkf };

const char* EstimatorTypeToString(EstimatorType type);
bool StringToEstimatorType(const std::string& name, EstimatorType* type);
std::vector<std::string> EstimatorTypeNames();

// Errors of the EKF's initial estimate against the true initial state (the filter starts
// at t = 0 from truth + error, with its initial standard deviations at least these).
struct InitialEstimateError {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    // NED
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // NED
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();  // roll, pitch, yaw
};

struct EstimationOptions {
  EstimatorType type = EstimatorType::kTruth;
  SensorOptions sensors;  // every sensor off by default
  InitialEstimateError initial_error;
  // The rotor-state observer's model: what the controller believes (the design
  // parameters).  Unset: the plant's parameters.
  std::optional<ParameterVector> observer_parameters;
  // The output stage [s]: each measurement update's correction of position, velocity and
  // attitude reaches the controller spread over this time constant instead of as a step at
  // the fix (a complementary output filter, as PX4 EKF2's EKF2_TAU_POS / EKF2_TAU_VEL, 0.25 s
  // there).  Between fixes the output moves as the filter's prediction does.  0: the
  // filter's estimate as it is.
  double output_time_constant_s = 0.0;

  bool any_sensor() const {
    return sensors.imu.enabled || sensors.gnss.enabled || sensors.baro.enabled || sensors.heading.enabled;
  }
  // False: the loop is the ideal one of the paper (nothing sampled, nothing logged).
  bool active() const { return type != EstimatorType::kTruth || any_sensor(); }
};

// Why the estimator cannot run on these sensors (the EKF without an IMU and GNSS), or
// empty: one rule for the scenario loader (which adds the file and line) and the check below.
std::string EstimatorSensorProblem(const EstimationOptions& options);

// The longest output time constant accepted [s].
inline constexpr double kMaxOutputTimeConstant_s = 10.0;

// The `estimator:` section (type, output_time_constant_s, initial_error) and its
// initial_error block; the sensors are their own section (SensorOptionTable).
const OptionTable& EstimationOptionTable();
const OptionTable& InitialEstimateErrorTable();

// Throws InputError naming the key for a value outside its declared range (the sensors'
// too) or an estimator without the sensors it needs (EstimatorSensorProblem).
void ValidateEstimationOptions(const EstimationOptions& options);

// RMS and maximum of the estimate's error against the truth, over the metrics window.
struct EstimationErrorMetrics {
  int samples = 0;
  double rms_position_m = 0.0;    // |p_hat - p|
  double rms_velocity_mps = 0.0;  // |v_hat - v|
  double rms_attitude_rad = 0.0;  // angle of the rotation between the estimated and true attitudes
  double max_position_m = 0.0;
  double max_velocity_mps = 0.0;
  double max_attitude_rad = 0.0;
  // Measurement updates over the whole run: accepted and rejected (by gate or as too old).
  long updates_accepted = 0;
  long updates_rejected = 0;
  // Health over the whole run (flight/status.h): the control samples with each flag set
  // (index = bit), the divergence detector's resets, and the largest position error
  // while dead reckoning [m] (0 if never).
  std::array<long, flight::kNumHealthFlags> flag_samples{};
  int resets = 0;
  double max_dead_reckoning_position_m = 0.0;
};

class StateEstimation {
 public:
  // `plant` gives gravity (the accelerometer reads the plant's) and, unless
  // options.observer_parameters is set, the observer's model; `precision` the flight
  // library's build the estimator runs in.  Throws InputError.
  StateEstimation(const EstimationOptions& options, const ParameterVector& plant, const StateVector& initial_state,
                  double control_period_s, int observer_substeps,
                  flight::Precision precision = flight::Precision::kDouble);

  // At the control sample t (increasing, one call per sample): samples the sensors from
  // the true state x and its derivative, runs the estimator, and returns what the
  // controller reads.  `last_command`: the saturated command sent at the previous sample
  // (drives the rotor observer).  Throws NumericalError if the filter fails.
  const StateVector& Sample(double t, const StateVector& x, const StateVector& x_dot, const InputVector& last_command);

  // The estimator's part of Sample, on measurements from elsewhere (a logged flight's,
  // `heli replay`): one control sample's measurements in the order SensorSuite::Sample
  // gives them.  Returns what the controller reads (the EKF's estimate; the EKF only).
  // Throws NumericalError if the filter fails.
  const StateVector& Estimate(const std::vector<Measurement>& measurements, const InputVector& last_command);
  // The estimator's health flags (flight/status.h); healthy without the EKF.
  flight::HealthFlags health() const { return estimator_ ? estimator_->health() : flight::kHealthy; }

  // What the controller reads before the first sample (to start its internal states):
  // the true state, plus the initial error for the EKF.
  StateVector InitialEstimate(const StateVector& initial_state) const;

  // Accumulates the estimation error of the last Sample when in the metrics window.
  void AddToMetrics(const StateVector& truth);
  EstimationErrorMetrics Metrics() const;

  // Log columns (after the simulator's own): the sensors' measurements and the true
  // specific force (runtime/estimation/sensors.h), then est_<state> for every plant state and the
  // estimated gyro and accelerometer biases, with the true ones beside them; then the
  // estimator's health as PX4's estimator_status gives it: est_health_flags (the
  // flight::HealthFlag bit field of the sample, docs/flight.md), the filter's 1-sigma
  // standard deviations est_std_{north,east,down} [m], est_std_v_{north,east,down} [m/s],
  // est_std_{roll,pitch,yaw} [rad], and the test ratios (NIS / gate, > 1 rejected) of the
  // latest update of each aiding kind, test_ratio_{gnss_position,gnss_velocity,baro,heading}.
  void AddLogColumns(LogRow* row) const;
  // The names and units of those columns for `options`, before any run.
  static std::vector<LogChannel> LogColumns(const EstimationOptions& options);

  const EstimationOptions& options() const { return options_; }
  // True when the controller reads the estimate (not the truth).
  bool estimates() const { return options_.type != EstimatorType::kTruth; }

 private:
  // Runs one measurement through the estimator (its output stage withholds an update's
  // correction).  Throws as InsEkf::Process.
  void Process(const Measurement& measurement);
  // One list of (name, unit, value) for both AddLogColumns and LogColumns.
  // `sensor_columns`: sensors.LogColumns(), built once.
  static void AddColumns(const SensorSuite& sensors, const std::vector<LogChannel>& sensor_columns,
                         const double* sensor_values, const StateVector& estimate, const InsEkfEstimate& ekf_estimate,
                         flight::HealthFlags health, const Eigen::Vector4d& test_ratios, LogRow* row);

  EstimationOptions options_;
  SensorSuite sensors_;
  std::unique_ptr<flight::SampledEstimator> estimator_;  // only for EstimatorType::kEkf
  StateVector estimate_ = StateVector::Zero();
  InsEkfEstimate ekf_estimate_;
  std::vector<Measurement> measurements_;
  std::vector<InnovationReport> reports_;
  std::vector<LogChannel> sensor_columns_;
  mutable std::vector<double> sensor_values_;  // scratch for the sensors' log values
  // Sums behind Metrics().
  int samples_ = 0;
  double sum_position_ = 0.0, sum_velocity_ = 0.0, sum_attitude_ = 0.0;
  double max_position_ = 0.0, max_velocity_ = 0.0, max_attitude_ = 0.0;
  long accepted_ = 0, rejected_ = 0;
  flight::HealthFlags health_ = flight::kHealthy;  // of the last Sample
  Eigen::Vector4d test_ratios_ = Eigen::Vector4d::Zero();
  std::array<long, flight::kNumHealthFlags> flag_samples_{};
  double max_dead_reckoning_position_m_ = 0.0;
};

}  // namespace heli
