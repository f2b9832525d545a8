#include "runtime/scenario/replay.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>

#include "flight/sample_time.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/control/controller.h"
#include "runtime/estimation/state_estimation.h"

namespace heli {
namespace {

// The scenario's reference as the flight library reads it.
class TrajectoryReference final : public flight::ReferenceSource {
 public:
  explicit TrajectoryReference(const ReferenceTrajectory& reference) : reference_(reference) {}
  ReferenceSample At(double time_s) const override { return reference_.Evaluate(time_s); }

 private:
  const ReferenceTrajectory& reference_;
};

bool Present(const std::vector<double>& column) { return !column.empty(); }
bool Present(const std::array<std::vector<double>, 3>& columns) { return !columns[0].empty(); }

// True when a sensor's columns hold a new sample at row k: their first finite values, or
// values that changed (every real sample carries noise).
bool NewSample(std::initializer_list<const std::vector<double>*> columns, size_t k) {
  bool finite = true, changed = k == 0;
  for (const std::vector<double>* c : columns) {
    if (!std::isfinite((*c)[k])) finite = false;
    if (k > 0 && !((*c)[k] == (*c)[k - 1])) changed = true;
  }
  return finite && changed;
}

Eigen::Vector3d At(const std::array<std::vector<double>, 3>& columns, size_t k) {
  return Eigen::Vector3d(columns[0][k], columns[1][k], columns[2][k]);
}

void CheckLength(const std::vector<double>& column, size_t n, const char* what) {
  if (!column.empty() && column.size() != n) {
    throw InputError(std::string("replay: ") + what + " has " + std::to_string(column.size()) + " rows, time " +
                     std::to_string(n));
  }
}

// One list of (name, unit, value) for ReplayColumns and every row.
void AddColumns(const ReplayOptions& options, bool log_attitude, double t, const StateVector& estimate,
                flight::HealthFlags estimator, const InputVector& command, const InputVector& sent,
                flight::HealthFlags controller, const Eigen::Vector3d& log_euler, LogRow* row) {
  row->Add("time", "s", t);
  for (int i = 0; i < kNumStates; ++i) {
    row->Add(std::string("est_") + plant::state::kInfo[i].name, plant::state::kInfo[i].unit, estimate(i));
  }
  row->Add("estimator_health", "1", static_cast<double>(estimator));
  if (options.controller) {
    for (int i = 0; i < kNumInputs; ++i) {
      row->Add(std::string(plant::input::kInfo[i].name) + "_cmd", plant::input::kInfo[i].unit, command(i));
    }
    for (int i = 0; i < kNumInputs; ++i) row->Add(plant::input::kInfo[i].name, plant::input::kInfo[i].unit, sent(i));
    row->Add("controller_health", "1", static_cast<double>(controller));
  }
  if (log_attitude) {
    row->Add("log_roll", "rad", log_euler(0));
    row->Add("log_pitch", "rad", log_euler(1));
    row->Add("log_yaw", "rad", log_euler(2));
  }
}

// Roll and pitch of the attitude in which the mean specific force of the first `align_s`
// seconds is gravity's reaction: f = R^T (0, 0, -g).
Eigen::Vector2d LevelFromAccelerometer(const ReplayLog& log, double align_s) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < log.time_s.size() && log.time_s[k] - log.time_s[0] <= align_s; ++k) {
    if (std::isfinite(log.accel_mps2[0][k])) sum += At(log.accel_mps2, k);
  }
  return Eigen::Vector2d(std::atan2(-sum(1), -sum(2)), std::atan2(sum(0), std::hypot(sum(1), sum(2))));
}

}  // namespace

RowSamples NewSamplesAt(const ReplayLog& log, size_t k) {
  RowSamples s;
  const auto& g = log.gyro_rad_s;
  const auto& a = log.accel_mps2;
  s.imu = Present(g) && Present(a) && NewSample({&g[0], &g[1], &g[2], &a[0], &a[1], &a[2]}, k);
  s.gnss = Present(log.gnss_position_ned_m) && Present(log.gnss_velocity_ned_mps) && Present(log.gnss_time_s) &&
           NewSample({&log.gnss_time_s}, k);
  s.baro = Present(log.baro_altitude_m) && NewSample({&log.baro_altitude_m}, k);
  s.heading = Present(log.heading_rad) && NewSample({&log.heading_rad}, k);
  return s;
}

std::vector<LogChannel> ReplayColumns(const ReplayOptions& options, bool log_attitude) {
  std::vector<LogChannel> columns;
  LogRow row = LogRow::Naming(&columns);
  AddColumns(options, log_attitude, 0.0, StateVector::Zero(), flight::kHealthy, InputVector::Zero(),
             InputVector::Zero(), flight::kHealthy, Eigen::Vector3d::Zero(), &row);
  return columns;
}

ReplayResult Replay(const Scenario& scenario, const ReplayLog& log, const ReplayOptions& options,
                    FlightRecorder* recorder) {
  const SimulationOptions& o = scenario.simulation;
  if (o.estimation.type != EstimatorType::kEkf) {
    throw InputError(scenario.path + ": estimator.type: a replay runs the EKF; set estimator.type: ekf");
  }
  if (options.controller && o.excitation.active()) {
    throw InputError(scenario.path + ": excitation: a replay of an excited flight is not supported");
  }
  const size_t n = log.time_s.size();
  if (!Present(log.gyro_rad_s) || !Present(log.accel_mps2)) throw InputError("replay: the log has no IMU samples");
  for (int i = 0; i < 3; ++i) {
    CheckLength(log.gyro_rad_s[i], n, "gyro"), CheckLength(log.accel_mps2[i], n, "accelerometer");
    CheckLength(log.gnss_position_ned_m[i], n, "GNSS position"),
        CheckLength(log.gnss_velocity_ned_mps[i], n, "GNSS velocity");
  }
  CheckLength(log.gnss_time_s, n, "gnss_time"), CheckLength(log.baro_altitude_m, n, "baro_altitude");
  CheckLength(log.heading_rad, n, "heading");
  for (int i = 0; i < 3; ++i) CheckLength(log.log_euler_rad[i], n, "the log's attitude");
  const bool log_attitude = Present(log.log_euler_rad);
  if (!(options.hold_position_hz >= 0.0) || !(options.align_s >= 0.0)) {
    throw InputError("replay: hold_position_hz and align_s must be >= 0");
  }
  if (n == 0) throw InputError("replay: the log has no rows");
  const bool gnss = Present(log.gnss_position_ned_m) && Present(log.gnss_velocity_ned_mps);
  if (gnss && !Present(log.gnss_time_s)) throw InputError("replay: GNSS fixes need their time of validity (gnss_time)");
  for (size_t k = 1; k < n; ++k) {
    if (!(log.time_s[k] > log.time_s[k - 1])) {
      throw InputError("replay: time " + FormatNumber(log.time_s[k], 17) + " s at row " + std::to_string(k + 1) +
                       " does not increase");
    }
  }

  // The estimator and the controller as the simulator builds them (runtime/simulation/simulator.cc).
  // Aligned with the log: its first accelerometer samples' level and its own first yaw.
  StateVector initial_state = scenario.initial_state;
  if (options.align_s > 0.0) {
    const Eigen::Vector2d level = LevelFromAccelerometer(log, options.align_s);
    initial_state(plant::state::kRoll) = level(0);
    initial_state(plant::state::kPitch) = level(1);
    if (log_attitude) initial_state(plant::state::kYaw) = log.log_euler_rad[2][0];
  }
  StateEstimation estimation(o.estimation, scenario.parameters.values, initial_state, o.control_period_s,
                             o.plant_substeps, o.flight.precision);
  std::unique_ptr<Controller> controller;
  std::unique_ptr<flight::SampledController> sampled;
  const TrajectoryReference reference(*scenario.reference);
  StateVector seen = estimation.InitialEstimate(initial_state);
  ReplayResult result;
  if (options.controller) {
    controller = MakeScenarioController(scenario);
    flight::StepOptions step;
    step.period_s = o.control_period_s;
    step.substeps = o.plant_substeps;
    step.input_limit = o.input_limit;
    sampled = controller->MakeSampled(step, o.flight.precision);
    if (!sampled) throw InputError("replay: controller " + controller->name() + " has no flight-library build");
    ThrowIfFailed(sampled->Reset(seen, scenario.reference->Evaluate(0.0)), controller->name());
    result.controller = controller->name();
  }

  std::vector<Measurement> measurements;
  InputVector command = InputVector::Zero(), sent = InputVector::Zero();
  std::vector<double> values;
  // The sensors' samples of row k in SensorSuite::Sample's order: IMU, baro, heading, GNSS.
  long held_fixes = 0;  // of hold_position_hz
  // The filter starts at t = 0: times from the log's first row.
  const double t0 = log.time_s[0];
  auto estimate = [&](size_t k) {
    const double t = log.time_s[k] - t0;
    measurements.clear();
    const RowSamples samples = NewSamplesAt(log, k);
    if (samples.imu) {
      ImuMeasurement m;
      m.time_s = t;
      m.gyro_rad_s = At(log.gyro_rad_s, k);
      m.accel_mps2 = At(log.accel_mps2, k);
      measurements.push_back(m);
      ++result.imu_samples;
    }
    if (samples.baro) {
      measurements.push_back(BaroMeasurement{t, log.baro_altitude_m[k]});
      ++result.baro_samples;
    }
    if (samples.heading) {
      measurements.push_back(HeadingMeasurement{t, log.heading_rad[k]});
      ++result.heading_samples;
    }
    if (samples.gnss) {
      GnssMeasurement m;
      m.time_s = log.gnss_time_s[k];
      m.delivery_time_s = t;
      m.position_ned_m = At(log.gnss_position_ned_m, k);
      m.velocity_ned_mps = At(log.gnss_velocity_ned_mps, k);
      measurements.push_back(m);
      ++result.gnss_fixes;
    }
    if (options.hold_position_hz > 0.0 &&
        t + flight::SampleTimeTolerance(t) >= static_cast<double>(held_fixes) / options.hold_position_hz) {
      GnssMeasurement m;
      m.time_s = t;
      m.delivery_time_s = t;
      measurements.push_back(m);
      ++held_fixes;
      ++result.gnss_fixes;
    }
    seen = estimation.Estimate(measurements, sent);
    if (!seen.allFinite()) {
      throw NumericalError("replay: the estimate is not finite at t = " + FormatNumber(t, 17) + " s");
    }
  };
  double sum_squares[3] = {0.0, 0.0, 0.0};
  AttitudeDifference& difference = result.attitude_difference;
  for (size_t k = 0; k < n; ++k) {
    const double t = log.time_s[k] - t0;
    // As in the loop: the sensors of a sample before the controller's output, except at the
    // first, where the controller reads the initial estimate and the sensors follow.
    if (k > 0 || !options.controller) estimate(k);
    flight::HealthFlags controller_health = flight::kHealthy;
    if (options.controller) {
      InputVector saturated;
      const flight::Status status = sampled->Output(t, seen, reference, &command, &saturated);
      if (status != flight::Status::kNotFinite) ThrowIfFailed(status, controller->name());
      if (!command.allFinite()) {
        throw NumericalError("replay: controller " + controller->name() +
                             " output is not finite at t = " + FormatNumber(t, 17) + " s");
      }
      sent = command.cwiseMax(-o.input_limit).cwiseMin(o.input_limit);
      if (sent != command) ++result.rows_saturated;
      if (k == 0) estimate(k);
      controller_health = sampled->health();
    }
    result.estimator_health |= estimation.health();
    result.controller_health |= controller_health;
    Eigen::Vector3d log_euler = Eigen::Vector3d::Zero();
    if (log_attitude) {
      log_euler = At(log.log_euler_rad, k);
      if (t + flight::SampleTimeTolerance(t) >= options.compare_after_s) {
        ++difference.rows;
        for (int i = 0; i < 3; ++i) {
          const double e = std::abs(WrapAngle(seen(plant::state::kRoll + i) - log_euler(i)));
          sum_squares[i] += e * e;
          difference.max_rad[i] = std::max(difference.max_rad[i], e);
        }
      }
    }
    if (recorder != nullptr) {
      LogRow row = LogRow::Values(&values);
      AddColumns(options, log_attitude, t, seen, estimation.health(), command, sent, controller_health, log_euler,
                 &row);
      recorder->Record(values);
    }
    if (options.controller) {
      const flight::Status status = sampled->Advance();
      if (!flight::Ok(status)) {
        throw NumericalError("replay: controller " + controller->name() + ": " + flight::StatusName(status) +
                             " at t = " + FormatNumber(t, 17) + " s");
      }
    }
    ++result.rows;
  }
  for (int i = 0; i < 3; ++i) {
    if (difference.rows > 0) difference.rms_rad[i] = std::sqrt(sum_squares[i] / static_cast<double>(difference.rows));
  }
  return result;
}

}  // namespace heli
