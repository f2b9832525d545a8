#include "runtime/simulation/simulator.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "flight/rk4.h"
#include "runtime/common/errors.h"
#include "runtime/simulation/option_tables.h"

namespace heli {
namespace {

namespace st = plant::state;

// [plant state | servo states | controller internal states integrated with the plant]
using SimVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kNumStates + 2 * kNumInputs + kMaxControllerStates, 1>;

// Classical RK4 is stable for h |lambda| up to about 2.8; the servos must stay well inside.
constexpr double kMaxServoStepProduct = 2.0;

// Per channel: the channel's own delay plus the simulation's common input delay.
InputVector TotalDelays(const SimulationOptions& options) {
  return options.actuators.delays_s() + InputVector::Constant(options.input_delay_s);
}

std::string Describe(const char* what, double value, const char* unit, double limit) {
  std::ostringstream s;
  s << what << " " << value << " " << unit << " exceeds the envelope limit " << limit << " " << unit;
  return s.str();
}

// Empty if x is inside the envelope, otherwise why not.
std::string EnvelopeViolation(const StateVector& x, const ReferenceSample& r, const EnvelopeLimits& e) {
  if (!x.allFinite()) return "non-finite state";
  for (const int i : {st::kRoll, st::kPitch}) {
    if (std::abs(x(i)) > e.max_tilt_rad) return Describe(plant::state::kInfo[i].name, x(i), "rad", e.max_tilt_rad);
  }
  for (const int i : {st::kRollRate, st::kPitchRate, st::kYawRate}) {
    if (std::abs(x(i)) > e.max_body_rate_rad_s) {
      return Describe(plant::state::kInfo[i].name, x(i), "rad/s", e.max_body_rate_rad_s);
    }
  }
  for (const int i : {st::kFlapLon, st::kFlapLat, st::kFlybarLon, st::kFlybarLat}) {
    if (std::abs(x(i)) > e.max_flapping_rad) {
      return Describe(plant::state::kInfo[i].name, x(i), "rad", e.max_flapping_rad);
    }
  }
  const double speed = x.segment<3>(st::kVNorth).norm();
  if (speed > e.max_speed_mps) return Describe("speed", speed, "m/s", e.max_speed_mps);
  const double error = (x.segment<3>(st::kNorth) - r.position).norm();
  if (error > e.max_position_error_m) return Describe("position error", error, "m", e.max_position_error_m);
  return "";
}

// The scenario's reference as the flight library reads it.
class TrajectoryReference final : public flight::ReferenceSource {
 public:
  explicit TrajectoryReference(const ReferenceTrajectory& reference) : reference_(reference) {}
  ReferenceSample At(double time_s) const override { return reference_.Evaluate(time_s); }

 private:
  const ReferenceTrajectory& reference_;
};

// The tracking errors of one sample.
struct TrackingErrors {
  double position_m = 0.0;  // |P - P_ref|
  double altitude_m = 0.0;  // down - down_ref
  double yaw_rad = 0.0;     // wrap(psi - psi_ref)
};

TrackingErrors ErrorsAt(const StateVector& x, const ReferenceSample& r) {
  return {(x.segment<3>(st::kNorth) - r.position).norm(), x(st::kDown) - r.position(2), WrapAngle(x(st::kYaw) - r.yaw)};
}

// What one log row shows of the plant and the loop at a sample.
struct PlantSample {
  double time_s = 0.0;
  StateVector state = StateVector::Zero();
  ReferenceSample reference;
  InputVector applied = InputVector::Zero();
  InputVector commanded = InputVector::Zero();
  double mass_kg = 0.0;
  WindVector wind = WindVector::Zero();
  double thrust_n = 0.0;
  double induced_velocity_mps = 0.0;
  TrackingErrors errors;
};

// The simulator's own log columns (docs/log-format.md), names and values in one list.
void AddPlantColumns(const PlantSample& s, LogRow* row) {
  row->Add("time", "s", s.time_s);
  for (int i = 0; i < kNumStates; ++i) row->Add(plant::state::kInfo[i].name, plant::state::kInfo[i].unit, s.state(i));
  const char* const axes[3] = {"north", "east", "down"};
  for (int i = 0; i < 3; ++i) row->Add(std::string("ref_") + axes[i], "m", s.reference.position(i));
  for (int i = 0; i < 3; ++i) row->Add(std::string("ref_v_") + axes[i], "m/s", s.reference.velocity(i));
  row->Add("ref_yaw", "rad", s.reference.yaw);
  for (int i = 0; i < kNumInputs; ++i) row->Add(plant::input::kInfo[i].name, plant::input::kInfo[i].unit, s.applied(i));
  for (int i = 0; i < kNumInputs; ++i) {
    row->Add(std::string(plant::input::kInfo[i].name) + "_cmd", plant::input::kInfo[i].unit, s.commanded(i));
  }
  row->Add("mass", "kg", s.mass_kg);
  for (int i = 0; i < kNumWind; ++i) row->Add(plant::wind::kInfo[i].name, plant::wind::kInfo[i].unit, s.wind(i));
  row->Add("thrust", "N", s.thrust_n);
  row->Add("induced_velocity", "m/s", s.induced_velocity_mps);
  row->Add("position_error", "m", s.errors.position_m);
  row->Add("altitude_error", "m", s.errors.altitude_m);
  row->Add("yaw_error", "rad", s.errors.yaw_rad);
}

// excitation_<input> [1] of every excited input: the signal added at the sample.
void AddExcitationColumns(const ExcitationOptions& excitation, const InputVector& value, LogRow* row) {
  for (int i = 0; i < kNumInputs; ++i) {
    if (excitation.excites(i)) row->Add(std::string("excitation_") + plant::input::kInfo[i].name, "1", value(i));
  }
}

// Sums behind the metrics of a run.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const SimulationOptions& options) : options_(options) {
    for (int i = 0; i < kNumInputs; ++i) oscillation_.emplace_back(options.control_period_s);
  }

  // `control_error_m`: |P_hat - P_ref| of what the controller read.
  void AddSample(double t, const TrackingErrors& e, double control_error_m, const InputVector& applied) {
    ++samples_;
    for (int i = 0; i < kNumInputs; ++i) {
      if (std::abs(applied(i)) >= options_.input_limit) ++saturated_by_input_[i];
    }
    if ((applied.array().abs() >= options_.input_limit).any()) ++saturated_;
    if (InWindow(t)) {
      TrackingMetrics& m = metrics_;
      ++m.samples;
      m.window_end_s = t;
      sum_position_ += e.position_m * e.position_m;
      sum_altitude_ += e.altitude_m * e.altitude_m;
      sum_yaw_ += e.yaw_rad * e.yaw_rad;
      sum_control_ += control_error_m * control_error_m;
      m.max_control_error_m = std::max(m.max_control_error_m, control_error_m);
      m.max_position_error_m = std::max(m.max_position_error_m, e.position_m);
      m.max_altitude_error_m = std::max(m.max_altitude_error_m, std::abs(e.altitude_m));
      m.max_yaw_error_rad = std::max(m.max_yaw_error_rad, std::abs(e.yaw_rad));
      for (int i = 0; i < kNumInputs; ++i) oscillation_[i].Add(t, applied(i));
      if (have_previous_) {
        for (int i = 0; i < kNumInputs; ++i) {
          const double rate = (applied(i) - previous_applied_(i)) / options_.control_period_s;
          sum_input_rate_[i] += rate * rate;
        }
        ++rate_samples_;
      }
    }
    previous_applied_ = applied;
    have_previous_ = true;
  }

  bool InWindow(double t) const {
    return t >= options_.metrics_start_s - kSampleTimeTolerance_s &&
           t <= options_.metrics_end_s + kSampleTimeTolerance_s;
  }

  void Finish(SimulationResult* result) {
    TrackingMetrics m = metrics_;
    if (m.samples > 0) {
      m.rms_position_error_m = std::sqrt(sum_position_ / m.samples);
      m.rms_control_error_m = std::sqrt(sum_control_ / m.samples);
      m.rms_altitude_error_m = std::sqrt(sum_altitude_ / m.samples);
      m.rms_yaw_error_rad = std::sqrt(sum_yaw_ / m.samples);
    }
    for (int i = 0; i < kNumInputs; ++i) {
      m.rms_input_rate_per_s[i] = rate_samples_ > 0 ? std::sqrt(sum_input_rate_[i] / rate_samples_) : 0.0;
      m.oscillation[i] = oscillation_[i].Finish();
      result->saturated_fraction_by_input[i] =
          samples_ > 0 ? static_cast<double>(saturated_by_input_[i]) / samples_ : 0.0;
    }
    result->metrics = m;
    result->saturated_fraction = samples_ > 0 ? static_cast<double>(saturated_) / samples_ : 0.0;
  }

 private:
  const SimulationOptions& options_;
  TrackingMetrics metrics_;
  double sum_position_ = 0.0, sum_altitude_ = 0.0, sum_yaw_ = 0.0, sum_control_ = 0.0;
  std::array<double, kNumInputs> sum_input_rate_{};
  long samples_ = 0, saturated_ = 0, rate_samples_ = 0;
  std::array<long, kNumInputs> saturated_by_input_{};
  std::vector<OscillationDetector> oscillation_;  // one per input
  InputVector previous_applied_ = InputVector::Zero();
  bool have_previous_ = false;
};

// One closed-loop run, stage by stage: events, controller sample, metrics and log,
// integration over the control period, envelope check.
class ClosedLoopRun {
 public:
  ClosedLoopRun(PlantModel plant, const Controller& controller, const ReferenceTrajectory& reference, WindField wind,
                const SimulationOptions& options, FlightRecorder* recorder)
      : plant_(std::move(plant)),
        controller_(controller),
        reference_(reference),
        reference_source_(reference),
        wind_(std::move(wind)),
        options_(options),
        recorder_(recorder),
        nz_(controller.num_internal_states()),
        servos_(options.actuators, options.input_limit),
        ns_(servos_.num_states()),
        ideal_actuators_(options.actuators.ideal() && options.input_delay_s == 0.0),
        excited_(options.excitation.active()),
        open_loop_(excited_ && options.excitation.mode == ExcitationMode::kOpenLoop),
        delay_(TotalDelays(options)),
        metrics_(options),
        mass_applied_(options.mass_changes.size(), false) {
    ValidateOptions();
    inflow_ = HoverInducedVelocity(plant_.parameters());
  }

  SimulationResult Run(const StateVector& initial_state) {
    const double dt = options_.control_period_s;
    const long steps = std::lround(options_.duration_s / dt);
    const Precision precision = options_.flight.precision;
    if (options_.estimation.active()) {
      estimation_ = std::make_unique<StateEstimation>(options_.estimation, plant_.parameters(), initial_state,
                                                      options_.control_period_s, options_.plant_substeps, precision);
    }
    // The flight computer's controller when it reads an estimate or flies in float;
    // otherwise (or for a controller without a flight-library build) its internal states
    // are integrated with the plant.
    if ((estimation_ && estimation_->estimates()) || precision != Precision::kDouble || options_.flight.sampled) {
      flight::StepOptions step;
      step.period_s = options_.control_period_s;
      step.substeps = options_.plant_substeps;
      step.input_limit = options_.input_limit;
      sampled_ = controller_.MakeSampled(step, precision);
      if (!sampled_ && precision != Precision::kDouble) {
        throw InputError("simulation.flight.precision: controller " + controller_.name() + " has no " +
                         PrecisionToString(precision) + " build in the flight library");
      }
    }
    nzi_ = sampled_ ? 0 : nz_;
    y_.resize(kNumStates + ns_ + nzi_);
    y_.head<kNumStates>() = initial_state;
    y_.segment(kNumStates, ns_).setZero();  // set at rest at the first command (first sample)
    seen_ = estimation_ ? estimation_->InitialEstimate(initial_state) : initial_state;
    if (sampled_) {
      ThrowIfFailed(sampled_->Reset(seen_, reference_.Evaluate(0.0)), controller_.name());
    } else if (nz_ > 0) {
      y_.tail(nz_) = controller_.InitialInternalState(seen_, reference_.Evaluate(0.0));
    }
    for (long k = 0; k <= steps; ++k) {
      const double t = k * dt;
      ApplyMassChanges(t);
      wind_.Advance(t);
      if (!SampleController(t)) break;
      result_.simulated_s = t;
      if (k == steps) break;
      if (!Integrate(t, (k + 1) * dt)) break;  // (k + 1) dt: divergence times on the sample grid
    }
    metrics_.Finish(&result_);
    if (estimation_) result_.estimation = estimation_->Metrics();
    result_.final_state = y_.head<kNumStates>();
    result_.final_internal = Internal();
    return result_;
  }

 private:
  void ValidateOptions() const {
    const SimulationOptions& o = options_;
    // Every option in its declared range (runtime/simulation/option_tables.h), as files are.
    ValidateSimulationOptions(o);
    if (!(o.duration_s >= 0.0)) throw InputError("simulation: duration_s must be >= 0");
    if (nz_ < 0 || nz_ > kMaxControllerStates) {
      throw InputError("controller " + controller_.name() + ": " + std::to_string(nz_) + " internal states, at most " +
                       std::to_string(kMaxControllerStates) + " supported");
    }
    if (!o.loop_gain_trim_input.allFinite()) throw InputError("simulation: the loop gain's trim input is not finite");
    if (o.excitation.active()) {
      const std::string problem = ExcitationSamplingProblem(o.excitation, o.control_period_s);
      if (!problem.empty()) throw InputError("simulation.control_period_s: " + problem);
      if (!o.excitation.open_loop_trim_input.allFinite()) throw InputError("excitation: the trim input is not finite");
    }
    const double h = o.control_period_s / o.plant_substeps;
    if (h * servos_.fastest_mode_per_s() > kMaxServoStepProduct) {
      throw InputError("simulation: the fastest servo mode (" + std::to_string(servos_.fastest_mode_per_s()) +
                       " 1/s) is too fast for RK4 steps of " + std::to_string(h) +
                       " s; raise simulation.plant_substeps");
    }
  }

  void ApplyMassChanges(double t) {
    for (size_t e = 0; e < options_.mass_changes.size(); ++e) {
      if (!mass_applied_[e] && options_.mass_changes[e].time_s <= t + kSampleTimeTolerance_s) {
        plant_.set_parameter(plant::parameter::kMass, options_.mass_changes[e].mass_kg);
        mass_applied_[e] = true;
      }
    }
  }

  // The controller's sample at t: saturated command into the delay line, metrics, log.
  // False if the run ends here (a non-finite controller output).
  bool SampleController(double t) {
    first_stage_ = FirstStage();
    const StateVector x = y_.head<kNumStates>();
    const InternalVector z = Internal();
    const ReferenceSample r = ReferenceAt(t);
    // The sensors sample before the controller's output, under the inputs acting until
    // now; at the first sample no input acted yet, so they sample after it (as if the
    // first command had been held before t = 0) and the controller reads the initial
    // estimate.
    if (estimation_ && !first_sample_ && !Estimate(t, x)) return false;
    const StateVector& seen = estimation_ ? seen_ : x;
    const double control_error_m = (seen.segment<3>(st::kNorth) - r.position).norm();
    // Open loop: the controller is disconnected, the trim input stands for its command.
    InputVector command;
    if (open_loop_) {
      command = options_.excitation.open_loop_trim_input;
    } else if (sampled_) {
      InputVector saturated;
      const flight::Status status = sampled_->Output(t, seen, reference_source_, &command, &saturated);
      if (status != flight::Status::kNotFinite) ThrowIfFailed(status, controller_.name());
    } else if (nzi_ > 0) {
      // Its internal states are integrated with the plant from (t, x, z) with the command
      // held: the first RK4 stage's dz/dt comes with the output where the laws give both
      // (`seen` is x here: a controller reading an estimate is sampled).
      first_stage_.has_internal_derivative = controller_.OutputAndDerivative(
          t, seen, z, r, options_.input_limit, &command, &first_stage_.internal_derivative);
    } else {
      command = controller_.Output(t, seen, z, r);
    }
    if (!command.allFinite()) {
      Diverge(t, "controller " + controller_.name() + " output is not finite");
      return false;
    }
    commanded_ = command.cwiseMax(-options_.input_limit).cwiseMin(options_.input_limit);
    actuator_command_ = ThroughLoopGain(commanded_);
    autopilot_command_ = commanded_;
    if (excited_) {
      excitation_ = options_.excitation.Value(t);
      actuator_command_ = Saturate(actuator_command_ + excitation_);
      autopilot_command_ = Saturate(commanded_ + excitation_);
    }
    if (ideal_actuators_) {
      held_ = actuator_command_;
    } else {
      delay_.Push(t, actuator_command_);
      if (first_sample_ && ns_ > 0) y_.segment(kNumStates, ns_) = servos_.InitialState(actuator_command_).head(ns_);
      held_ = servos_.Output(y_.segment(kNumStates, ns_), delay_.Value(t));
    }
    if (estimation_ && first_sample_ && !Estimate(t, x)) return false;
    first_sample_ = false;
    const TrackingErrors errors = ErrorsAt(x, r);
    metrics_.AddSample(t, errors, control_error_m, actuator_command_);
    if (estimation_ && metrics_.InWindow(t)) estimation_->AddToMetrics(x);
    if (recorder_ != nullptr) Record(t, x, z, r, command, errors);
    return true;
  }

  // What the actuators receive of the saturated command u: u itself, or with a loop gain k
  // u_trim + k (u - u_trim), saturated.
  InputVector ThroughLoopGain(const InputVector& u) const {
    if (options_.loop_gain == 1.0) return u;
    const InputVector& trim = options_.loop_gain_trim_input;
    return Saturate(trim + options_.loop_gain * (u - trim));
  }

  InputVector Saturate(const InputVector& u) const {
    return u.cwiseMax(-options_.input_limit).cwiseMin(options_.input_limit);
  }

  // The sensors at t read the true state and its derivative under the inputs held_; the
  // estimator's result is what the controller reads until the next sample.
  bool Estimate(double t, const StateVector& x) {
    try {
      double inflow = inflow_;  // a copy: sampling the sensors does not move the warm start
      const StateVector x_dot = plant_.Derivative(x, held_, wind_.At(t), &inflow);
      seen_ = estimation_->Sample(t, x, x_dot, autopilot_command_);
    } catch (const NumericalError& e) {
      Diverge(t, std::string("estimator: ") + e.what());
      return false;
    }
    if (!seen_.allFinite()) {
      Diverge(t, "estimator: the estimate is not finite");
      return false;
    }
    return true;
  }

  void Record(double t, const StateVector& x, const InternalVector& z, const ReferenceSample& r,
              const InputVector& command, const TrackingErrors& errors) {
    PlantSample s;
    s.time_s = t;
    s.state = x;
    s.reference = r;
    s.applied = held_;
    s.commanded = command;
    s.mass_kg = plant_.parameters()(plant::parameter::kMass);
    s.wind = wind_.At(t);
    s.errors = errors;
    ControllerSnapshot snapshot;
    snapshot.time_s = t;
    snapshot.state = estimation_ ? seen_ : x;
    // On a copy of the warm start, so that logging does not change the run.
    double inflow = inflow_;
    try {
      snapshot.state_derivative = plant_.Derivative(x, held_, s.wind, &inflow);
      // The same arguments as the period's first RK4 stage (held_ is what acts from t).
      first_stage_.has_plant_derivative = true;
      first_stage_.plant_derivative = snapshot.state_derivative;
      first_stage_.inflow = inflow;
    } catch (const NumericalError&) {
      snapshot.state_derivative.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    snapshot.internal = z;
    snapshot.reference = r;
    snapshot.applied_input = commanded_;
    s.thrust_n = plant_.Rotor(x, held_, s.wind, inflow).thrust_n;
    s.induced_velocity_mps = inflow;

    LogRow plant_columns = LogRow::Values(&row_);
    AddPlantColumns(s, &plant_columns);
    if (excited_) AddExcitationColumns(options_.excitation, excitation_, &plant_columns);
    if (estimation_) estimation_->AddLogColumns(&plant_columns);
    controller_.AddLogColumns(snapshot, &plant_columns);
    recorder_->Record(row_);
  }

  // The controller's internal states: the flight computer's, or those integrated with the plant.
  InternalVector Internal() const { return sampled_ ? sampled_->internal_state() : InternalVector(y_.tail(nz_)); }

  // Plant, servo and controller states over [t, t + dt], the commands held.  False if the
  // run diverged (reported at t_next, the next sample's time).
  bool Integrate(double t, double t_next) {
    const double h = options_.control_period_s / options_.plant_substeps;
    InputVector delayed = actuator_command_;  // the command at the servos (after the delay)
    const bool reads_estimate = estimation_ && estimation_->estimates();
    bool at_sample = true;  // the first evaluation is the first stage, at (t, y_)
    auto derivative = [&](double time, const SimVector& state) {
      const bool sample_stage = at_sample;
      at_sample = false;
      SimVector dy(kNumStates + ns_ + nzi_);
      const StateVector x = state.head<kNumStates>();
      InputVector applied = held_;
      if (!ideal_actuators_) {
        applied = servos_.Output(state.segment(kNumStates, ns_), delayed);
        if (ns_ > 0) servos_.Derivative(state.segment(kNumStates, ns_), delayed, dy.segment(kNumStates, ns_));
      }
      if (sample_stage && first_stage_.has_plant_derivative) {
        dy.head<kNumStates>() = first_stage_.plant_derivative;
        inflow_ = first_stage_.inflow;
      } else {
        dy.head<kNumStates>() = plant_.Derivative(x, applied, wind_.At(time), &inflow_);
      }
      if (nzi_ > 0 && open_loop_) {
        dy.tail(nz_).setZero();  // the controller is disconnected: its states are frozen
      } else if (nzi_ > 0 && sample_stage && first_stage_.has_internal_derivative) {
        dy.tail(nz_) = first_stage_.internal_derivative;
      } else if (nzi_ > 0) {
        InternalVector z_dot(nz_);
        controller_.InternalDerivative(time, reads_estimate ? seen_ : x, InternalVector(state.tail(nz_)),
                                       ReferenceAt(time), commanded_, &z_dot);
        dy.tail(nz_) = z_dot;
      }
      return dy;
    };
    try {
      for (int s = 0; s < options_.plant_substeps; ++s) {
        const double start = t + s * h;
        if (ideal_actuators_) {
          y_ = Rk4Step(derivative, start, y_, h);
          continue;
        }
        // Split the step where a delayed command switches, so the delay is exact.
        const double end = start + h;
        double from = start;
        while (true) {
          delayed = delay_.Value(from);
          const double change = delay_.NextChange(from);
          if (change >= end - TransportDelay::kTimeTolerance_s) {
            y_ = Rk4Step(derivative, from, y_, from == start ? h : end - from);
            break;
          }
          y_ = Rk4Step(derivative, from, y_, change - from);
          from = change;
        }
      }
    } catch (const NumericalError& e) {
      Diverge(t_next, e.what());
      return false;
    }
    // The flight computer's controller over the same period (frozen in open loop).
    if (sampled_ && !open_loop_) {
      const flight::Status status = sampled_->Advance();
      if (!flight::Ok(status)) {
        Diverge(t_next, "controller " + controller_.name() + ": " + flight::StatusName(status));
        return false;
      }
    }
    const bool internal_finite = !sampled_ || sampled_->internal_state().allFinite();
    const std::string violation =
        EnvelopeViolation(y_.head<kNumStates>(), ReferenceAt(t + options_.control_period_s), options_.envelope);
    if (!violation.empty() || !y_.allFinite() || !internal_finite) {
      Diverge(t_next, violation.empty() ? "non-finite controller state" : violation);
      return false;
    }
    return true;
  }

  // The reference at t.  It is a function of t alone, and the RK4 stages ask for it twice
  // at a time (k2 and k3 at t + h/2; a substep's k1 at the previous one's k4), the
  // envelope check and the next sample again: the last value is kept, the same sample.
  const ReferenceSample& ReferenceAt(double t) {
    if (!has_last_reference_ || t != last_reference_time_s_) {
      last_reference_ = reference_.Evaluate(t);
      last_reference_time_s_ = t;
      has_last_reference_ = true;
    }
    return last_reference_;
  }

  void Diverge(double t, const std::string& cause) {
    result_.diverged = true;
    result_.divergence_time_s = t;
    result_.divergence_cause = cause;
  }

  PlantModel plant_;
  const Controller& controller_;
  const ReferenceTrajectory& reference_;
  const TrajectoryReference reference_source_;
  WindField wind_;
  const SimulationOptions& options_;
  FlightRecorder* recorder_;
  const int nz_;  // the controller's internal states
  int nzi_ = 0;   // ... integrated with the plant (0 when the flight library steps them)
  ServoBank servos_;
  const int ns_;                // servo states
  const bool ideal_actuators_;  // no servo, no delay: the commands act directly
  const bool excited_;          // an excitation is added to the commands
  const bool open_loop_;        // ... and the controller is disconnected
  TransportDelay delay_;
  MetricsAccumulator metrics_;
  std::vector<bool> mass_applied_;
  SimulationResult result_;
  SimVector y_;
  double inflow_ = 0.0;              // warm start of the inflow solve
  bool has_last_reference_ = false;  // ReferenceAt's last evaluation
  double last_reference_time_s_ = 0.0;
  ReferenceSample last_reference_;
  bool first_sample_ = true;
  InputVector commanded_ = InputVector::Zero();          // the controller's saturated command
  InputVector actuator_command_ = InputVector::Zero();   // what the actuators receive (loop gain, excitation)
  InputVector autopilot_command_ = InputVector::Zero();  // what the autopilot sends: command + excitation
  InputVector excitation_ = InputVector::Zero();         // the excitation at the sample
  InputVector held_ = InputVector::Zero();               // inputs acting on the plant at the sample
  std::vector<double> row_;
  std::unique_ptr<StateEstimation> estimation_;         // null: the controller reads the truth, no sensors
  std::unique_ptr<flight::SampledController> sampled_;  // null: internal states integrated with the plant
  StateVector seen_ = StateVector::Zero();              // what the controller read at the last sample
  // What the sample computed at the period's first RK4 stage (t, y_, the command held): the
  // controller's dz/dt with its output, the plant's derivative with the log row.  The
  // same values as evaluating them again there, computed once.
  struct FirstStage {
    bool has_internal_derivative = false;
    InternalVector internal_derivative;
    bool has_plant_derivative = false;
    StateVector plant_derivative = StateVector::Zero();
    double inflow = 0.0;  // the plant derivative's solved inflow
  } first_stage_;
};

}  // namespace

std::vector<LogChannel> FlightLogColumns(const Controller& controller, const SimulationOptions& options) {
  std::vector<LogChannel> columns;
  LogRow row = LogRow::Naming(&columns);
  AddPlantColumns(PlantSample{}, &row);
  AddExcitationColumns(options.excitation, InputVector::Zero(), &row);
  if (options.estimation.active()) {
    for (const LogChannel& c : StateEstimation::LogColumns(options.estimation)) columns.push_back(c);
  }
  for (const LogChannel& c : controller.LogColumns()) columns.push_back(c);
  return columns;
}

SimulationResult Simulate(PlantModel plant, const Controller& controller, const ReferenceTrajectory& reference,
                          WindField wind, const StateVector& initial_state, const SimulationOptions& options,
                          FlightRecorder* recorder) {
  const auto started = std::chrono::steady_clock::now();
  ClosedLoopRun run(std::move(plant), controller, reference, std::move(wind), options, recorder);
  SimulationResult result = run.Run(initial_state);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace heli
