// The C interface (flight/c_api/heli_flight.h) over the flight library: the one file that
// uses the library's C++ API, so that a change of that API is met here alone.
//
// A handle is a heli_flight header followed by an Engine<Scalar> in the caller's storage:
// the state estimator (EKF with kFlightComputerEkfHistory steps, output stage, rotor
// observer), the controller's laws (PID or backstepping, constructed in place) and the
// ControllerStep that samples them.  Construction does all the work that may take long
// (the laws convert their settings once); a step allocates nothing.  Compiled with
// -fno-exceptions -fno-rtti like the library.  HELI_FLIGHT_FLOAT_ONLY leaves the double
// build out (a microcontroller without double-precision floating point).
#include "flight/c_api/heli_flight.h"

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>

#include "flight/c_api/heli_flight_config.h"
#ifndef HELI_FLIGHT_NO_HEAP
#include <cstdlib>
#endif

#include "flight/control/backstepping.h"
#include "flight/control/controller_step.h"
#include "flight/control/pid.h"
#include "flight/estimation/rotor_state_observer.h"
#include "flight/estimation/state_estimator.h"
#include "generated/backstepping/model_info.h"
#include "generated/helicopter/model_info.h"

namespace heli {
namespace flight {
namespace {

static_assert(HELI_FLIGHT_NUM_INPUTS == kNumInputs, "heli_flight.h: inputs");
static_assert(HELI_FLIGHT_NUM_PLANT_PARAMETERS == kNumParameters, "heli_flight.h: plant parameters");
static_assert(HELI_FLIGHT_NUM_BACKSTEPPING_PARAMETERS == bs::parameter::kSize, "heli_flight.h: backstepping");
static_assert(HELI_FLIGHT_NUM_ROTOR_STATES == kRotorObserverStates, "heli_flight.h: rotor states");
static_assert(HELI_FLIGHT_EKF_HISTORY == kFlightComputerEkfHistory, "heli_flight.h: EKF history");
static_assert(HELI_FLIGHT_HEALTH_INFLOW_FAILED == kInflowFailed &&
                  HELI_FLIGHT_HEALTH_OUTPUT_NOT_FINITE == kOutputNotFinite &&
                  HELI_FLIGHT_HEALTH_INTERNAL_STATE_NOT_FINITE == kInternalStateNotFinite &&
                  HELI_FLIGHT_HEALTH_AIDING_REJECTED == kAidingRejected &&
                  HELI_FLIGHT_HEALTH_ESTIMATOR_FAILED == kEstimatorFailed &&
                  HELI_FLIGHT_HEALTH_SENSOR_NOT_FINITE == kSensorNotFinite && HELI_FLIGHT_HEALTH_IMU_GAP == kImuGap &&
                  HELI_FLIGHT_HEALTH_DEAD_RECKONING == kDeadReckoning &&
                  HELI_FLIGHT_HEALTH_ESTIMATOR_RESET == kEstimatorReset &&
                  HELI_FLIGHT_HEALTH_COMMAND_HELD == kCommandHeld,
              "heli_flight.h: health flags are flight/status.h's");
// The commands' fields in the plant's input order.
static_assert(plant::input::kDeltaLat == 0 && plant::input::kDeltaLon == 1 && plant::input::kDeltaCol == 2 &&
                  plant::input::kDeltaPed == 3,
              "heli_flight_commands: input order");

namespace st = plant::state;

heli_flight_status ToC(Status status) {
  switch (status) {
    case Status::kOk: return HELI_FLIGHT_OK;
    case Status::kInvalidConfiguration: return HELI_FLIGHT_ERROR_INVALID_CONFIG;
    case Status::kInvalidInput: return HELI_FLIGHT_ERROR_INVALID_INPUT;
    case Status::kNotFinite: return HELI_FLIGHT_ERROR_NOT_FINITE;
    case Status::kInflowNotConverged: return HELI_FLIGHT_ERROR_INFLOW;
    case Status::kNotPositiveDefinite: return HELI_FLIGHT_ERROR_NOT_POSITIVE_DEFINITE;
    case Status::kNotInitialized: return HELI_FLIGHT_ERROR_NOT_INITIALIZED;
  }
  return HELI_FLIGHT_ERROR_FAILED;
}

bool Finite(const double* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}
bool Positive(const double* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!(values[i] > 0.0 && std::isfinite(values[i]))) return false;
  }
  return true;
}

// --- the C config as the library's settings ---------------------------------------------

PidGains ToPidGains(const heli_flight_pid_gains& g) {
  PidGains p;
  p.collective_trim = g.collective_trim;
  p.kp_z = g.kp_z, p.ki_z = g.ki_z, p.kd_z = g.kd_z;
  p.kp_x = g.kp_x, p.ki_x = g.ki_x, p.kd_x = g.kd_x;
  p.k_pitch = g.k_pitch, p.k_pitch_rate = g.k_pitch_rate;
  p.kp_y = g.kp_y, p.ki_y = g.ki_y, p.kd_y = g.kd_y;
  p.k_roll = g.k_roll, p.k_roll_rate = g.k_roll_rate;
  p.kp_yaw = g.kp_yaw, p.ki_yaw = g.ki_yaw, p.kd_yaw = g.kd_yaw;
  return p;
}

CommandFilterOptions ToFilter(const heli_flight_command_filter& f) {
  CommandFilterOptions o;
  o.natural_frequency_rad_s = f.natural_frequency_rad_s;
  o.damping = f.damping;
  o.magnitude_limit = f.magnitude_limit;
  o.rate_limit = f.rate_limit;
  return o;
}
heli_flight_command_filter FromFilter(const CommandFilterOptions& o) {
  return {o.natural_frequency_rad_s, o.damping, o.magnitude_limit, o.rate_limit};
}

BacksteppingSettings ToBacksteppingSettings(const heli_flight_config& c) {
  const heli_flight_backstepping_gains& g = c.backstepping;
  BacksteppingSettings s;
  s.networks =
      g.networks == HELI_FLIGHT_NETWORKS_FULL_WEIGHTS ? NetworkKind::kFullWeights : NetworkKind::kLeastParameter;
  s.derivatives =
      g.derivatives == HELI_FLIGHT_DERIVATIVES_ANALYTIC ? DerivativeSource::kAnalytic : DerivativeSource::kFilter;
  s.mass_estimator =
      g.mass_estimator == HELI_FLIGHT_MASS_FORCE_BALANCE ? MassEstimator::kForceBalance : MassEstimator::kLyapunov;
  s.parameters = Eigen::Map<const ControllerParameters>(g.parameters);
  s.initial_mass_estimate_kg = g.initial_mass_estimate_kg;
  s.min_mass_estimate_kg = g.min_mass_estimate_kg;
  s.max_mass_estimate_kg = g.max_mass_estimate_kg;
  s.initial_gamma_hat = Eigen::Map<const Eigen::Vector4d>(g.initial_gamma_hat);
  s.max_gamma_hat = Eigen::Map<const Eigen::Vector4d>(g.max_gamma_hat);
  s.weight_rate = Eigen::Map<const Eigen::Vector4d>(g.weight_rate);
  s.weight_leakage = Eigen::Map<const Eigen::Vector4d>(g.weight_leakage);
  s.filter_v = ToFilter(g.filter_v);
  s.filter_r = ToFilter(g.filter_r);
  s.filter_psi = ToFilter(g.filter_psi);
  s.input_limit = c.input_limit;
  s.air_density = g.air_density, s.rotor_radius = g.rotor_radius, s.rotor_speed = g.rotor_speed;
  s.thrust_gain_k1 = g.thrust_gain_k1, s.collective_gain = g.collective_gain, s.collective_offset = g.collective_offset;
  s.design_parameters = Eigen::Map<const Parameters<double>>(c.design_parameters);
  const heli_flight_force_balance& f = g.force_balance;
  ForceBalanceOptions& o = s.force_balance;
  o.filter_time_constant_s = f.filter_time_constant_s, o.excitation_time_constant_s = f.excitation_time_constant_s;
  o.excitation_threshold = f.excitation_threshold, o.forgetting_per_s = f.forgetting_per_s;
  o.force_noise_n = f.force_noise_n, o.adaptation_rate_per_s = f.adaptation_rate_per_s;
  o.wind_gain_per_s = f.wind_gain_per_s, o.initial_mass_std_kg = f.initial_mass_std_kg;
  o.initial_wind_std_mps = f.initial_wind_std_mps, o.max_mass_std_kg = f.max_mass_std_kg;
  o.gravity_mps2 = f.gravity_mps2;
  s.disturbance_compensation = g.disturbance_compensation != 0;
  s.disturbance_observer_bandwidth_rad_s = g.disturbance_observer_bandwidth_rad_s;
  s.disturbance_compensation_limit_mps2 = g.disturbance_compensation_limit_mps2;
  return s;
}

StateEstimatorOptions ToEstimatorOptions(const heli_flight_config& c) {
  const heli_flight_ekf_options& e = c.ekf;
  StateEstimatorOptions s;
  InsEkfOptions& o = s.ekf;
  o.gravity_mps2 = e.gravity_mps2;
  o.gyro_noise_density_rad_s_sqrt_hz = e.gyro_noise_density_rad_s_sqrt_hz;
  o.accel_noise_density_mps2_sqrt_hz = e.accel_noise_density_mps2_sqrt_hz;
  o.gyro_bias_random_walk_rad_s2_sqrt_hz = e.gyro_bias_random_walk_rad_s2_sqrt_hz;
  o.accel_bias_random_walk_mps3_sqrt_hz = e.accel_bias_random_walk_mps3_sqrt_hz;
  o.baro_bias_random_walk_m_sqrt_s = e.baro_bias_random_walk_m_sqrt_s;
  o.gnss_position_std_horizontal_m = e.gnss_position_std_horizontal_m;
  o.gnss_position_std_vertical_m = e.gnss_position_std_vertical_m;
  o.gnss_velocity_std_horizontal_mps = e.gnss_velocity_std_horizontal_mps;
  o.gnss_velocity_std_vertical_mps = e.gnss_velocity_std_vertical_mps;
  o.baro_std_m = e.baro_std_m;
  o.heading_std_rad = e.heading_std_rad;
  o.initial_gyro_bias_std_rad_s = e.initial_gyro_bias_std_rad_s;
  o.initial_accel_bias_std_mps2 = e.initial_accel_bias_std_mps2;
  o.initial_baro_bias_std_m = e.initial_baro_bias_std_m;
  o.gate_gnss_position = e.gate_gnss_position;
  o.gate_gnss_velocity = e.gate_gnss_velocity;
  o.gate_baro = e.gate_baro;
  o.gate_heading = e.gate_heading;
  o.history_length = e.history_length;
  o.max_imu_interval_s = e.max_imu_interval_s;
  s.output_time_constant_s = e.output_time_constant_s;
  s.observer_parameters = Eigen::Map<const Parameters<double>>(c.design_parameters);
  s.control_period_s = c.control_period_s;
  s.observer_substeps = e.observer_substeps;
  return s;
}

StepOptions ToStepOptions(const heli_flight_config& c) {
  StepOptions s;
  s.period_s = c.control_period_s;
  s.substeps = c.controller_substeps;
  s.input_limit = c.input_limit;
  return s;
}

// A C enum field as the integer the caller stored: C lets any int be stored in it, while in
// C++ loading a value outside the enumerators' range is undefined (UBSan's enum check), so an
// unvalidated configuration is read through this.
template <typename Enum>
int StoredValue(const Enum& field) {
  std::underlying_type_t<Enum> value;
  std::memcpy(&value, &field, sizeof value);
  return static_cast<int>(value);
}

// What the settings cannot be, beyond the library's own checks (those run when the engine
// is built).
bool ConfigShapeOk(const heli_flight_config& c) {
  if (StoredValue(c.controller) != HELI_FLIGHT_CONTROLLER_PID &&
      StoredValue(c.controller) != HELI_FLIGHT_CONTROLLER_BACKSTEPPING)
    return false;
  const heli_flight_backstepping_gains& b = c.backstepping;
  if (c.controller == HELI_FLIGHT_CONTROLLER_BACKSTEPPING &&
      ((StoredValue(b.networks) != HELI_FLIGHT_NETWORKS_LEAST_PARAMETER &&
        StoredValue(b.networks) != HELI_FLIGHT_NETWORKS_FULL_WEIGHTS) ||
       (StoredValue(b.derivatives) != HELI_FLIGHT_DERIVATIVES_FILTER &&
        StoredValue(b.derivatives) != HELI_FLIGHT_DERIVATIVES_ANALYTIC) ||
       (StoredValue(b.mass_estimator) != HELI_FLIGHT_MASS_LYAPUNOV &&
        StoredValue(b.mass_estimator) != HELI_FLIGHT_MASS_FORCE_BALANCE) ||
       (b.disturbance_compensation != 0 && b.disturbance_compensation != 1) ||
       !Finite(b.parameters, HELI_FLIGHT_NUM_BACKSTEPPING_PARAMETERS))) {
    return false;
  }
  if (c.controller == HELI_FLIGHT_CONTROLLER_PID &&
      !Finite(&c.pid.collective_trim, sizeof(heli_flight_pid_gains) / sizeof(double))) {
    return false;
  }
  if (!(c.control_period_s > 0.0 && c.control_period_s < 1.0) || !(c.input_limit > 0.0) || !Finite(&c.input_limit, 1) ||
      c.controller_substeps < 1 || c.controller_substeps > 64 || c.ekf.observer_substeps < 1 ||
      c.ekf.observer_substeps > 64 || !(c.ekf.output_time_constant_s >= 0.0 && c.ekf.output_time_constant_s <= 10.0) ||
      !Finite(c.design_parameters, HELI_FLIGHT_NUM_PLANT_PARAMETERS)) {
    return false;
  }
  const heli_flight_initial_estimate& i = c.initial;
  return Finite(&i.time_s, 1) && Finite(i.position_ned_m, 3) && Finite(i.velocity_ned_mps, 3) &&
         Finite(i.euler_rad, 3) && Finite(i.rotor_states, HELI_FLIGHT_NUM_ROTOR_STATES) &&
         Positive(i.position_std_m, 3) && Positive(i.velocity_std_mps, 3) && Positive(&i.tilt_std_rad, 1) &&
         Positive(&i.yaw_std_rad, 1);
}

// --- the reference between samples -------------------------------------------------------

// The last reference sample and its Taylor polynomial in Scalar (the ControllerStep reads
// it at the sample and at its Runge-Kutta stages).
template <typename Scalar>
class TaylorReference final : public ReferenceSource {
 public:
  void Set(const heli_flight_reference& r) {
    time_s_ = r.time_s;
    using Map = Eigen::Map<const Eigen::Vector3f>;
    sample_.position = Map(r.position_ned_m).cast<Scalar>();
    sample_.velocity = Map(r.velocity_ned_mps).cast<Scalar>();
    sample_.acceleration = Map(r.acceleration_ned_mps2).cast<Scalar>();
    sample_.jerk = Map(r.jerk_ned_mps3).cast<Scalar>();
    sample_.snap = Map(r.snap_ned_mps4).cast<Scalar>();
    sample_.yaw = Scalar(r.yaw_rad);
    sample_.yaw_rate = Scalar(r.yaw_rate_rad_s);
    sample_.yaw_acceleration = Scalar(r.yaw_acceleration_rad_s2);
    sample_.yaw_jerk = Scalar(r.yaw_jerk_rad_s3);
    set_ = true;
  }
  // Hold the estimate's position and heading.
  void Hold(double time_s, const State<Scalar>& x) {
    time_s_ = time_s;
    sample_ = Reference<Scalar>();
    sample_.position = x.template segment<3>(st::kNorth);
    sample_.yaw = x(st::kYaw);
    set_ = true;
  }
  bool set() const { return set_; }
  void Clear() { set_ = false; }

  Reference<Scalar> AtScalar(double time_s) const {
    const Scalar tau = Scalar(time_s - time_s_);
    const Scalar half(0.5), third(Scalar(1) / Scalar(3)), quarter(0.25);
    const Reference<Scalar>& s = sample_;
    Reference<Scalar> r;
    r.snap = s.snap;
    r.jerk = s.jerk + tau * s.snap;
    r.acceleration = s.acceleration + tau * (s.jerk + (half * tau) * s.snap);
    r.velocity = s.velocity + tau * (s.acceleration + (half * tau) * (s.jerk + (third * tau) * s.snap));
    r.position =
        s.position +
        tau * (s.velocity + (half * tau) * (s.acceleration + (third * tau) * (s.jerk + (quarter * tau) * s.snap)));
    r.yaw_jerk = s.yaw_jerk;
    r.yaw_acceleration = s.yaw_acceleration + tau * s.yaw_jerk;
    r.yaw_rate = s.yaw_rate + tau * (s.yaw_acceleration + half * tau * s.yaw_jerk);
    r.yaw = s.yaw + tau * (s.yaw_rate + half * tau * (s.yaw_acceleration + third * tau * s.yaw_jerk));
    return r;
  }
  Reference<double> At(double time_s) const override { return AtScalar(time_s).template Cast<double>(); }

 private:
  double time_s_ = 0.0;
  Reference<Scalar> sample_;
  bool set_ = false;
};

// --- one handle's flight computer ---------------------------------------------------------

class EngineBase {
 public:
  virtual ~EngineBase() = default;
  virtual heli_flight_status status() const = 0;
  virtual void SetReference(const heli_flight_reference& reference) = 0;
  virtual heli_flight_status Step(const heli_flight_sensors& samples, double time_s, heli_flight_commands* out) = 0;
  virtual void Report(heli_flight_report* report) const = 0;
  void SetClock(heli_flight_clock clock, void* context) {
    clock_ = clock;
    clock_context_ = context;
  }
  heli_flight_clock clock() const { return clock_; }
  void* clock_context() const { return clock_context_; }
  const heli_flight_timing& timing() const { return timing_; }

 protected:
  uint32_t Now() const { return clock_ != nullptr ? clock_(clock_context_) : 0u; }
  heli_flight_clock clock_ = nullptr;
  void* clock_context_ = nullptr;
  heli_flight_timing timing_ = {0, 0, 0, 0};
};

template <typename Scalar>
class Engine final : public EngineBase {
 public:
  using Estimator = StateEstimator<Scalar, kFlightComputerEkfHistory>;

  explicit Engine(const heli_flight_config& config)
      : config_(config),
        estimator_(ToEstimatorOptions(config), StartState(config)),
        laws_(MakeLaws(config, laws_storage_)),
        step_(*laws_, ToStepOptions(config)) {
    status_ = Check();
  }
  ~Engine() override { laws_->~ControllerLaws<Scalar>(); }
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  heli_flight_status status() const override { return status_; }

  void SetReference(const heli_flight_reference& reference) override { reference_.Set(reference); }

  heli_flight_status Step(const heli_flight_sensors& s, double time_s, heli_flight_commands* out) override {
    if (status_ != HELI_FLIGHT_OK) {
      WriteCommands(out);
      return HELI_FLIGHT_ERROR_FAILED;
    }
    if (!std::isfinite(time_s) || (steps_ > 0 && !(time_s > time_s_))) {
      WriteCommands(out);
      return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
    }
    health_ = 0;
    heli_flight_status result = HELI_FLIGHT_OK;
    const uint32_t start = Now();
    estimator_.BeginSample();
    if (s.valid & HELI_FLIGHT_SAMPLE_IMU) {
      ImuSample<Scalar> imu;
      imu.time_s = s.imu_time_s;
      imu.gyro_rad_s = Eigen::Map<const Eigen::Vector3f>(s.gyro_rad_s).cast<Scalar>();
      imu.accel_mps2 = Eigen::Map<const Eigen::Vector3f>(s.accel_mps2).cast<Scalar>();
      const Status status = estimator_.ProcessImu(imu);
      // An IMU sample back in time or after a gap is dropped (the filter keeps its state):
      // the step goes on, and says so.
      if (status == Status::kInvalidInput) result = HELI_FLIGHT_ERROR_INVALID_INPUT;
      if (!Aiding(status)) return Fail(status, out);
    }
    const uint32_t after_imu = Now();
    if (s.valid & HELI_FLIGHT_SAMPLE_BARO) {
      if (!Aiding(estimator_.ProcessBaro(s.baro_time_s, Scalar(s.baro_altitude_m)))) return Fail(last_failure_, out);
    }
    if (s.valid & HELI_FLIGHT_SAMPLE_HEADING) {
      if (!Aiding(estimator_.ProcessHeading(s.heading_time_s, Scalar(s.heading_rad)))) return Fail(last_failure_, out);
    }
    if (s.valid & HELI_FLIGHT_SAMPLE_GNSS) {
      GnssSample<Scalar> fix;
      fix.time_s = s.gnss_time_s;
      fix.position_ned_m = Eigen::Map<const Eigen::Vector3f>(s.gnss_position_ned_m).cast<Scalar>();
      fix.velocity_ned_mps = Eigen::Map<const Eigen::Vector3f>(s.gnss_velocity_ned_mps).cast<Scalar>();
      if (!Aiding(estimator_.ProcessGnss(fix))) return Fail(last_failure_, out);
    }
    const uint32_t after_aiding = Now();
    estimator_.EndSample(command_, &estimate_);
    health_ |= estimator_.health();
    const uint32_t after_estimate = Now();

    if (!reference_.set()) {
      reference_.Hold(time_s, estimate_);
      health_ |= HELI_FLIGHT_HEALTH_NO_REFERENCE;
    }
    if (!controller_started_) {
      const Status reset = step_.Reset(estimate_, reference_.AtScalar(time_s));
      if (!Ok(reset)) return Fail(reset, out);
      controller_started_ = true;
    }
    Input<Scalar> output, command;
    const Status status = step_.Output(time_s, estimate_, reference_, &output, &command);
    if (!Ok(status)) {
      health_ |= step_.health();
      return Fail(status, out);
    }
    const Status advanced = step_.Advance();
    health_ |= step_.health();
    if (!Ok(advanced)) return Fail(advanced, out);
    const uint32_t end = Now();

    command_ = command;
    if ((command.array().abs() >= Scalar(config_.input_limit)).any()) health_ |= HELI_FLIGHT_HEALTH_SATURATED;
    time_s_ = time_s;
    ++steps_;
    timing_ = {after_imu - start, after_aiding - after_imu, after_estimate - after_aiding, end - after_estimate};
    last_step_status_ = result;
    WriteCommands(out);
    return result;
  }

  void Report(heli_flight_report* r) const override {
    r->status = status_ != HELI_FLIGHT_OK ? status_ : last_step_status_;
    r->health = health_;
    r->steps = steps_;
    r->time_s = time_s_;
    for (int i = 0; i < 3; ++i) {
      r->position_ned_m[i] = float(estimate_(st::kNorth + i));
      r->velocity_ned_mps[i] = float(estimate_(st::kVNorth + i));
      r->euler_rad[i] = float(estimate_(st::kRoll + i));
      r->body_rate_rad_s[i] = float(estimate_(st::kRollRate + i));
      r->gyro_bias_rad_s[i] = float(estimator_.ekf_estimate().gyro_bias_rad_s(i));
      r->accel_bias_mps2[i] = float(estimator_.ekf_estimate().accel_bias_mps2(i));
    }
    r->baro_bias_m = float(estimator_.ekf_estimate().baro_bias_m);
    for (int i = 0; i < kRotorObserverStates; ++i) r->rotor_states[i] = float(estimate_(kRotorObserverPlantIndex[i]));
    r->mass_estimate_kg = 0.0f;
    if (config_.controller == HELI_FLIGHT_CONTROLLER_BACKSTEPPING && controller_started_) {
      const auto& backstepping = static_cast<const Backstepping<Scalar>&>(*laws_);
      r->mass_estimate_kg = float(step_.internal_state()(backstepping.layout().mass_estimate()));
    }
  }

 private:
  // The laws' storage: the larger of the two controllers.
  static constexpr std::size_t kLawsBytes = sizeof(Pid<Scalar>) > sizeof(Backstepping<Scalar>)
                                                ? sizeof(Pid<Scalar>)
                                                : sizeof(Backstepping<Scalar>);
  static constexpr std::size_t kLawsAlignment = alignof(Pid<Scalar>) > alignof(Backstepping<Scalar>)
                                                    ? alignof(Pid<Scalar>)
                                                    : alignof(Backstepping<Scalar>);

  static State<Scalar> StartState(const heli_flight_config& c) {
    State<double> x = State<double>::Zero();
    x.segment<3>(st::kNorth) = Eigen::Map<const Eigen::Vector3d>(c.initial.position_ned_m);
    x.segment<3>(st::kVNorth) = Eigen::Map<const Eigen::Vector3d>(c.initial.velocity_ned_mps);
    x.segment<3>(st::kRoll) = Eigen::Map<const Eigen::Vector3d>(c.initial.euler_rad);
    for (int i = 0; i < kRotorObserverStates; ++i) x(kRotorObserverPlantIndex[i]) = c.initial.rotor_states[i];
    return x.cast<Scalar>();
  }

  static ControllerLaws<Scalar>* MakeLaws(const heli_flight_config& c, unsigned char* storage) {
    if (c.controller == HELI_FLIGHT_CONTROLLER_BACKSTEPPING) {
      return new (storage) Backstepping<Scalar>(ToBacksteppingSettings(c));
    }
    return new (storage) Pid<Scalar>(ToPidGains(c.pid), c.input_limit);
  }

  // The library's own checks of the settings, then the filter's start.
  heli_flight_status Check() {
    if (config_.controller == HELI_FLIGHT_CONTROLLER_BACKSTEPPING &&
        !Ok(static_cast<const Backstepping<Scalar>&>(*laws_).status())) {
      return HELI_FLIGHT_ERROR_INVALID_CONFIG;
    }
    if (!Ok(CheckStepOptions(step_.options(), laws_->num_internal_states()))) return HELI_FLIGHT_ERROR_INVALID_CONFIG;
    if (!Ok(estimator_.status())) return HELI_FLIGHT_ERROR_INVALID_CONFIG;
    const heli_flight_initial_estimate& i = config_.initial;
    EkfInitialState<Scalar> initial;
    initial.time_s = i.time_s;
    initial.position_ned_m = Eigen::Map<const Eigen::Vector3d>(i.position_ned_m).cast<Scalar>();
    initial.velocity_ned_mps = Eigen::Map<const Eigen::Vector3d>(i.velocity_ned_mps).cast<Scalar>();
    initial.euler_rad = Eigen::Map<const Eigen::Vector3d>(i.euler_rad).cast<Scalar>();
    initial.covariance = InitialCovariance<Scalar>(ToEstimatorOptions(config_).ekf,
                                                   Eigen::Map<const Eigen::Vector3d>(i.position_std_m).cast<Scalar>(),
                                                   Eigen::Map<const Eigen::Vector3d>(i.velocity_std_mps).cast<Scalar>(),
                                                   Scalar(i.tilt_std_rad), Scalar(i.yaw_std_rad));
    if (!Ok(estimator_.Initialize(initial))) return HELI_FLIGHT_ERROR_INVALID_CONFIG;
    return HELI_FLIGHT_OK;
  }

  // False for a failure of the estimator (kept in last_failure_); a measurement it could
  // not use (out of order) is a health flag.
  bool Aiding(Status status) {
    if (status == Status::kInvalidInput) {
      health_ |= HELI_FLIGHT_HEALTH_AIDING_REJECTED;
      return true;
    }
    if (Ok(status)) return true;
    health_ |= HELI_FLIGHT_HEALTH_ESTIMATOR_FAILED;
    last_failure_ = status;
    return false;
  }

  heli_flight_status Fail(Status status, heli_flight_commands* out) {
    status_ = ToC(status);
    WriteCommands(out);
    return status_;
  }

  void WriteCommands(heli_flight_commands* out) const {
    out->lateral = float(command_(plant::input::kDeltaLat));
    out->longitudinal = float(command_(plant::input::kDeltaLon));
    out->collective = float(command_(plant::input::kDeltaCol));
    out->pedal = float(command_(plant::input::kDeltaPed));
  }

  const heli_flight_config& config_;  // the handle's, which outlives the engine
  Estimator estimator_;
  alignas(kLawsAlignment) unsigned char laws_storage_[kLawsBytes];
  ControllerLaws<Scalar>* laws_;
  ControllerStep<Scalar> step_;
  TaylorReference<Scalar> reference_;
  heli_flight_status status_ = HELI_FLIGHT_OK;
  heli_flight_status last_step_status_ = HELI_FLIGHT_OK;
  Status last_failure_ = Status::kOk;
  bool controller_started_ = false;
  State<Scalar> estimate_ = State<Scalar>::Zero();
  Input<Scalar> command_ = Input<Scalar>::Zero();  // the last good one, saturated
  double time_s_ = 0.0;
  uint32_t steps_ = 0;
  uint32_t health_ = 0;
};

template <typename Scalar>
constexpr std::size_t EngineBytes() {
  return sizeof(Engine<Scalar>) + alignof(Engine<Scalar>);
}

}  // namespace

void FillConfig(const StepOptions& step, heli_flight_config* c) {
  c->control_period_s = step.period_s;
  c->controller_substeps = step.substeps;
  c->input_limit = step.input_limit;
}

void FillConfig(const PidGains& p, heli_flight_config* c) {
  heli_flight_pid_gains& g = c->pid;
  g.collective_trim = p.collective_trim;
  g.kp_z = p.kp_z, g.ki_z = p.ki_z, g.kd_z = p.kd_z;
  g.kp_x = p.kp_x, g.ki_x = p.ki_x, g.kd_x = p.kd_x;
  g.k_pitch = p.k_pitch, g.k_pitch_rate = p.k_pitch_rate;
  g.kp_y = p.kp_y, g.ki_y = p.ki_y, g.kd_y = p.kd_y;
  g.k_roll = p.k_roll, g.k_roll_rate = p.k_roll_rate;
  g.kp_yaw = p.kp_yaw, g.ki_yaw = p.ki_yaw, g.kd_yaw = p.kd_yaw;
}

void FillConfig(const BacksteppingSettings& s, heli_flight_config* c) {
  heli_flight_backstepping_gains& g = c->backstepping;
  g.networks = s.networks == NetworkKind::kFullWeights ? HELI_FLIGHT_NETWORKS_FULL_WEIGHTS
                                                       : HELI_FLIGHT_NETWORKS_LEAST_PARAMETER;
  g.derivatives =
      s.derivatives == DerivativeSource::kAnalytic ? HELI_FLIGHT_DERIVATIVES_ANALYTIC : HELI_FLIGHT_DERIVATIVES_FILTER;
  g.mass_estimator =
      s.mass_estimator == MassEstimator::kForceBalance ? HELI_FLIGHT_MASS_FORCE_BALANCE : HELI_FLIGHT_MASS_LYAPUNOV;
  for (int i = 0; i < HELI_FLIGHT_NUM_BACKSTEPPING_PARAMETERS; ++i) g.parameters[i] = s.parameters(i);
  g.initial_mass_estimate_kg = s.initial_mass_estimate_kg;
  g.min_mass_estimate_kg = s.min_mass_estimate_kg;
  g.max_mass_estimate_kg = s.max_mass_estimate_kg;
  for (int i = 0; i < 4; ++i) {
    g.initial_gamma_hat[i] = s.initial_gamma_hat(i);
    g.max_gamma_hat[i] = s.max_gamma_hat(i);
    g.weight_rate[i] = s.weight_rate(i);
    g.weight_leakage[i] = s.weight_leakage(i);
  }
  g.filter_v = FromFilter(s.filter_v);
  g.filter_r = FromFilter(s.filter_r);
  g.filter_psi = FromFilter(s.filter_psi);
  g.air_density = s.air_density, g.rotor_radius = s.rotor_radius, g.rotor_speed = s.rotor_speed;
  g.thrust_gain_k1 = s.thrust_gain_k1, g.collective_gain = s.collective_gain, g.collective_offset = s.collective_offset;
  const ForceBalanceOptions& f = s.force_balance;
  g.force_balance = {f.filter_time_constant_s,
                     f.excitation_time_constant_s,
                     f.excitation_threshold,
                     f.forgetting_per_s,
                     f.force_noise_n,
                     f.adaptation_rate_per_s,
                     f.wind_gain_per_s,
                     f.initial_mass_std_kg,
                     f.initial_wind_std_mps,
                     f.max_mass_std_kg,
                     f.gravity_mps2};
  g.disturbance_compensation = s.disturbance_compensation ? 1 : 0;
  g.disturbance_observer_bandwidth_rad_s = s.disturbance_observer_bandwidth_rad_s;
  g.disturbance_compensation_limit_mps2 = s.disturbance_compensation_limit_mps2;
  for (int i = 0; i < HELI_FLIGHT_NUM_PLANT_PARAMETERS; ++i) c->design_parameters[i] = s.design_parameters(i);
}

void FillConfig(const StateEstimatorOptions& e, heli_flight_config* c) {
  const InsEkfOptions& o = e.ekf;
  heli_flight_ekf_options& k = c->ekf;
  k.gravity_mps2 = o.gravity_mps2;
  k.gyro_noise_density_rad_s_sqrt_hz = o.gyro_noise_density_rad_s_sqrt_hz;
  k.accel_noise_density_mps2_sqrt_hz = o.accel_noise_density_mps2_sqrt_hz;
  k.gyro_bias_random_walk_rad_s2_sqrt_hz = o.gyro_bias_random_walk_rad_s2_sqrt_hz;
  k.accel_bias_random_walk_mps3_sqrt_hz = o.accel_bias_random_walk_mps3_sqrt_hz;
  k.baro_bias_random_walk_m_sqrt_s = o.baro_bias_random_walk_m_sqrt_s;
  k.gnss_position_std_horizontal_m = o.gnss_position_std_horizontal_m;
  k.gnss_position_std_vertical_m = o.gnss_position_std_vertical_m;
  k.gnss_velocity_std_horizontal_mps = o.gnss_velocity_std_horizontal_mps;
  k.gnss_velocity_std_vertical_mps = o.gnss_velocity_std_vertical_mps;
  k.baro_std_m = o.baro_std_m;
  k.heading_std_rad = o.heading_std_rad;
  k.initial_gyro_bias_std_rad_s = o.initial_gyro_bias_std_rad_s;
  k.initial_accel_bias_std_mps2 = o.initial_accel_bias_std_mps2;
  k.initial_baro_bias_std_m = o.initial_baro_bias_std_m;
  k.gate_gnss_position = o.gate_gnss_position;
  k.gate_gnss_velocity = o.gate_gnss_velocity;
  k.gate_baro = o.gate_baro;
  k.gate_heading = o.gate_heading;
  k.history_length = o.history_length < kFlightComputerEkfHistory ? o.history_length : kFlightComputerEkfHistory;
  k.max_imu_interval_s = o.max_imu_interval_s;
  k.output_time_constant_s = e.output_time_constant_s;
  k.observer_substeps = e.observer_substeps;
}

}  // namespace flight
}  // namespace heli

// The handle: the config it was made with (for reset) and its engine, in the same storage.
struct heli_flight {
  heli_flight_config config;
  heli::flight::EngineBase* engine;
  unsigned char* engine_storage;  // aligned for either engine
  bool heap;
};

namespace {

using heli::flight::Engine;
using heli::flight::EngineBytes;

constexpr std::size_t kHandleBytes = sizeof(heli_flight) + alignof(heli_flight);
static_assert(kHandleBytes + EngineBytes<float>() <= HELI_FLIGHT_STORAGE_BYTES,
              "HELI_FLIGHT_STORAGE_BYTES too small for a float handle");
#ifndef HELI_FLIGHT_FLOAT_ONLY
static_assert(kHandleBytes + EngineBytes<double>() <= HELI_FLIGHT_STORAGE_BYTES_DOUBLE,
              "HELI_FLIGHT_STORAGE_BYTES_DOUBLE too small for a double handle");
#endif

unsigned char* AlignUp(void* p, std::size_t alignment) {
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(p);
  return reinterpret_cast<unsigned char*>((a + alignment - 1) / alignment * alignment);
}

bool PrecisionAvailable(int precision) {
#ifdef HELI_FLIGHT_FLOAT_ONLY
  return precision == HELI_FLIGHT_PRECISION_FLOAT;
#else
  return precision == HELI_FLIGHT_PRECISION_FLOAT || precision == HELI_FLIGHT_PRECISION_DOUBLE;
#endif
}

// Builds the engine of handle->config in its storage; the engine's status.
heli_flight_status BuildEngine(heli_flight* handle) {
  if (handle->config.precision == HELI_FLIGHT_PRECISION_FLOAT) {
    handle->engine = new (AlignUp(handle->engine_storage, alignof(Engine<float>))) Engine<float>(handle->config);
  }
#ifndef HELI_FLIGHT_FLOAT_ONLY
  else {
    handle->engine = new (AlignUp(handle->engine_storage, alignof(Engine<double>))) Engine<double>(handle->config);
  }
#endif
  return handle->engine->status();
}

heli_flight_status CreateIn(const heli_flight_config* config, void* storage, std::size_t bytes, bool heap,
                            heli_flight** out) {
  if (config == nullptr || storage == nullptr || out == nullptr) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  if (!PrecisionAvailable(heli::flight::StoredValue(config->precision)) || !heli::flight::ConfigShapeOk(*config)) {
    return HELI_FLIGHT_ERROR_INVALID_CONFIG;
  }
  if (bytes < heli_flight_storage_bytes(config)) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  heli_flight* handle = new (AlignUp(storage, alignof(heli_flight))) heli_flight;
  handle->config = *config;
  handle->engine_storage = reinterpret_cast<unsigned char*>(handle) + sizeof(heli_flight);
  handle->heap = heap;
  const heli_flight_status status = BuildEngine(handle);
  if (status != HELI_FLIGHT_OK) {
    handle->engine->~EngineBase();
    handle->~heli_flight();
    return status;
  }
  *out = handle;
  return HELI_FLIGHT_OK;
}

}  // namespace

extern "C" {

const char* heli_flight_status_name(heli_flight_status status) {
  switch (status) {
    case HELI_FLIGHT_OK: return "ok";
    case HELI_FLIGHT_ERROR_INVALID_CONFIG: return "invalid_config";
    case HELI_FLIGHT_ERROR_INVALID_ARGUMENT: return "invalid_argument";
    case HELI_FLIGHT_ERROR_INVALID_INPUT: return "invalid_input";
    case HELI_FLIGHT_ERROR_NOT_FINITE: return "not_finite";
    case HELI_FLIGHT_ERROR_INFLOW: return "inflow_not_converged";
    case HELI_FLIGHT_ERROR_NOT_POSITIVE_DEFINITE: return "not_positive_definite";
    case HELI_FLIGHT_ERROR_NOT_INITIALIZED: return "not_initialized";
    case HELI_FLIGHT_ERROR_FAILED: return "failed";
  }
  return "unknown";
}

void heli_flight_default_config(heli_flight_config* config) {
  if (config == nullptr) return;
  using namespace heli::flight;
  heli_flight_config& c = *config;
  c = heli_flight_config();
  c.controller = HELI_FLIGHT_CONTROLLER_PID;
  c.precision = HELI_FLIGHT_PRECISION_FLOAT;
  FillConfig(StepOptions(), &c);
  FillConfig(BacksteppingSettings(), &c);
  FillConfig(StateEstimatorOptions(), &c);
  const InsEkfOptions o;
  heli_flight_initial_estimate& i = c.initial;
  for (int j = 0; j < 3; ++j) {
    i.position_std_m[j] = 1.0;
    i.velocity_std_mps[j] = 0.1;
  }
  i.tilt_std_rad = o.initial_tilt_std_rad;
  i.yaw_std_rad = o.initial_yaw_std_rad;
}

size_t heli_flight_storage_bytes(const heli_flight_config* config) {
  if (config == nullptr) return 0;
  if (heli::flight::StoredValue(config->precision) == HELI_FLIGHT_PRECISION_FLOAT)
    return kHandleBytes + EngineBytes<float>();
#ifndef HELI_FLIGHT_FLOAT_ONLY
  if (heli::flight::StoredValue(config->precision) == HELI_FLIGHT_PRECISION_DOUBLE)
    return kHandleBytes + EngineBytes<double>();
#endif
  return 0;
}

heli_flight_status heli_flight_create_static(const heli_flight_config* config, void* storage, size_t bytes,
                                             heli_flight** handle) {
  return CreateIn(config, storage, bytes, false, handle);
}

#ifndef HELI_FLIGHT_NO_HEAP
heli_flight_status heli_flight_create(const heli_flight_config* config, heli_flight** handle) {
  if (config == nullptr || handle == nullptr) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  *handle = nullptr;
  const std::size_t bytes = heli_flight_storage_bytes(config);
  if (bytes == 0) return HELI_FLIGHT_ERROR_INVALID_CONFIG;
  void* storage = std::malloc(bytes);
  if (storage == nullptr) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  const heli_flight_status status = CreateIn(config, storage, bytes, true, handle);
  if (status != HELI_FLIGHT_OK) std::free(storage);
  return status;
}

void heli_flight_destroy(heli_flight* handle) {
  if (handle == nullptr) return;
  handle->engine->~EngineBase();
  const bool heap = handle->heap;
  void* storage = handle->engine_storage - sizeof(heli_flight);
  handle->~heli_flight();
  if (heap) std::free(storage);
}
#endif

heli_flight_status heli_flight_reset(heli_flight* handle) {
  if (handle == nullptr) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  const heli_flight_clock clock = handle->engine->clock();
  void* const context = handle->engine->clock_context();
  handle->engine->~EngineBase();
  const heli_flight_status status = BuildEngine(handle);
  handle->engine->SetClock(clock, context);
  return status;
}

heli_flight_status heli_flight_set_reference(heli_flight* handle, const heli_flight_reference* reference) {
  if (handle == nullptr || reference == nullptr) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  handle->engine->SetReference(*reference);
  return HELI_FLIGHT_OK;
}

heli_flight_status heli_flight_step(heli_flight* handle, const heli_flight_sensors* samples, double time_s,
                                    heli_flight_commands* out) {
  if (handle == nullptr || samples == nullptr || out == nullptr) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  return handle->engine->Step(*samples, time_s, out);
}

heli_flight_status heli_flight_read_report(const heli_flight* handle, heli_flight_report* report) {
  if (handle == nullptr || report == nullptr) return HELI_FLIGHT_ERROR_INVALID_ARGUMENT;
  handle->engine->Report(report);
  return HELI_FLIGHT_OK;
}

void heli_flight_set_clock(heli_flight* handle, heli_flight_clock clock, void* context) {
  if (handle != nullptr) handle->engine->SetClock(clock, context);
}

void heli_flight_last_timing(const heli_flight* handle, heli_flight_timing* timing) {
  if (handle != nullptr && timing != nullptr) *timing = handle->engine->timing();
}

}  // extern "C"
