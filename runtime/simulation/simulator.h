// Closed-loop simulation: the generated plant integrated with fixed-step RK4, a
// controller sampled every control period with zero-order hold on its (saturated)
// inputs, its internal states integrated with the plant, wind, and plant-mass events
// (the airdrop).  Divergence - a non-finite value, a failed inflow solve, or leaving the
// stated envelope - is detected, reported with its time and cause, and ends the run.
//
// Actuators (runtime/simulation/actuators.h): the saturated commands go through a transport delay and
// the servos, whose states are integrated with the plant; with ideal actuators the
// commands act directly.  The metrics count what the controller asks for (its saturated
// commands); the log has both the applied inputs (servo outputs) and the commands.
//
// Excitation (runtime/simulation/excitation.h): in closed loop the designed signal is added to the
// controller's saturated command (after the loop gain) and the sum saturated again, before
// the actuators; the controller's internal states see its own command, the rotor observer
// the sum (what the autopilot sends).  In open loop the controller is disconnected (its
// internal states frozen) and the actuators receive the trim input plus the excitation.
// Either way the metrics (saturation, input rates) count the sum.
//
// Sensors and the estimator (runtime/estimation/state_estimation.h): at each sample the sensors read
// the truth, the estimator runs, and the controller reads its estimate, held over the
// period for its internal states too; with the truth estimator (or no sensors) the
// controller reads the true state.
//
// Recording a log does not change the run: what the log needs (the true state derivative,
// the rotor) is evaluated on a copy of the inflow warm start, so a run with a log and one
// without give the same results bit for bit.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "runtime/control/controller.h"
#include "runtime/estimation/state_estimation.h"
#include "runtime/model/plant_model.h"
#include "runtime/simulation/actuators.h"
#include "runtime/simulation/excitation.h"
#include "runtime/simulation/oscillation.h"
#include "runtime/simulation/reference_trajectory.h"
#include "runtime/simulation/wind_field.h"

namespace heli {

// Leaving any of these ends the run as diverged.
struct EnvelopeLimits {
  double max_tilt_rad = 1.2;            // |roll|, |pitch|
  double max_body_rate_rad_s = 10.0;    // |p|, |q|, |r|
  double max_speed_mps = 40.0;          // |v|
  double max_position_error_m = 100.0;  // |P - P_ref|
  double max_flapping_rad = 0.6;        // |a|, |b|, |c|, |d|
};

struct MassChange {
  double time_s = 0.0;
  double mass_kg = 0.0;
};

// Times are compared with this tolerance [s] where they come from sums of control periods
// (an event at 25 s fires at the sample k dt = 25 s although k dt may be 25 - 1e-15).
inline constexpr double kSampleTimeTolerance_s = 1e-9;

struct SimulationOptions {
  double duration_s = 10.0;
  double control_period_s = 0.01;  // the paper's 0.01 s
  int plant_substeps = 2;          // RK4 steps per control period
  double input_limit = 1.0;        // inputs saturated to [-limit, limit]
  // Transport delay between the controller and the actuators [s], any value >= 0, added
  // to each channel's own delay (0: the inputs act from the sample at which they are
  // computed).  Exact: an RK4 step is split where a delayed command switches.
  double input_delay_s = 0.0;
  // Broken-loop gain at the plant input (the classical gain-margin test): the actuators
  // receive u_trim + loop_gain (u - u_trim), saturated again to the input limit, instead
  // of the controller's saturated command u; the controller (its integrators, filters and
  // anti-windup) still sees its own u.  1 (default): u itself, bit for bit.  The metrics
  // count the input the actuators receive.  docs/simulator.md.
  double loop_gain = 1.0;
  InputVector loop_gain_trim_input = InputVector::Zero();  // u_trim [1], e.g. the trim at the start
  // Servos, rate limits and per-channel delays between the controller and the plant
  // (runtime/simulation/actuators.h); ideal by default.
  ActuatorOptions actuators;
  // Designed excitation for identification (runtime/simulation/excitation.h); none by default.
  ExcitationOptions excitation;
  // Sensors and what the controller reads (runtime/estimation/state_estimation.h); the truth through
  // no sensors by default.
  EstimationOptions estimation;
  EnvelopeLimits envelope;
  std::vector<MassChange> mass_changes;
  // Tracking metrics are taken over samples with start <= t <= end.
  double metrics_start_s = 0.0;
  double metrics_end_s = std::numeric_limits<double>::infinity();
};

// Over the control samples inside the metrics window (up to a divergence, if any).
struct TrackingMetrics {
  int samples = 0;
  double window_end_s = 0.0;  // time of the last sample in the window (earlier than asked if diverged)
  // Tracking: the truth against the reference.
  double rms_position_error_m = 0.0;
  double max_position_error_m = 0.0;
  double rms_altitude_error_m = 0.0;
  double max_altitude_error_m = 0.0;
  double rms_yaw_error_rad = 0.0;
  double max_yaw_error_rad = 0.0;
  // Control: what the controller read (the estimate; the truth in the ideal loop) against the
  // reference, |P_hat - P_ref| (3-D).  The tracking error is this plus the estimation error
  // (SimulationResult::estimation), so the two say which one limits the flight.
  double rms_control_error_m = 0.0;
  double max_control_error_m = 0.0;
  // RMS of (u_k - u_{k-1}) / dt of each applied input, in input order [1/s].
  std::array<double, kNumInputs> rms_input_rate_per_s{};
  // The dominant oscillation of each applied input over sliding windows
  // (runtime/simulation/oscillation.h), in input order.
  std::array<OscillationFigures, kNumInputs> oscillation{};
  bool any_oscillation() const {
    return std::any_of(oscillation.begin(), oscillation.end(),
                       [](const OscillationFigures& f) { return f.oscillating; });
  }
  // The names of the oscillating inputs, in input order.
  std::vector<std::string> oscillating_inputs() const {
    std::vector<std::string> names;
    for (int i = 0; i < kNumInputs; ++i) {
      if (oscillation[i].oscillating) names.push_back(plant::input::kInfo[i].name);
    }
    return names;
  }
  // The sum over the inputs of their worst window's excess (OscillationFigures::excess).
  double oscillation_excess() const {
    double sum = 0.0;
    for (const OscillationFigures& f : oscillation) sum += f.excess;
    return sum;
  }
};

struct SimulationResult {
  bool diverged = false;
  double divergence_time_s = std::numeric_limits<double>::quiet_NaN();
  std::string divergence_cause;
  double simulated_s = 0.0;
  TrackingMetrics metrics;
  // Over every control sample of the run: the fraction with any applied input at its limit,
  // and the fraction with each input at its limit (input order).
  double saturated_fraction = 0.0;
  std::array<double, kNumInputs> saturated_fraction_by_input{};
  // When sensors or an estimator ran: the estimate's error over the metrics window.
  std::optional<EstimationErrorMetrics> estimation;
  StateVector final_state = StateVector::Zero();
  InternalVector final_internal;
  double wall_time_s = 0.0;
};

// Receives one row per control step; columns are those of FlightLogColumns().
class FlightRecorder {
 public:
  virtual ~FlightRecorder() = default;
  virtual void Record(const std::vector<double>& row) = 0;
};

// Log columns: time, state, reference, applied and commanded inputs, true mass, wind,
// rotor thrust and inflow, tracking errors, excitation_<input> of every excited input,
// then (when options.estimation is active) the measurements and estimates, then the
// controller's internals.
std::vector<LogChannel> FlightLogColumns(const Controller& controller, const SimulationOptions& options = {});

// Runs one simulation.  `plant` and `wind` are taken by value: the run changes the
// plant's mass and advances the turbulence.  Throws InputError on invalid options.
SimulationResult Simulate(PlantModel plant, const Controller& controller, const ReferenceTrajectory& reference,
                          WindField wind, const StateVector& initial_state, const SimulationOptions& options,
                          FlightRecorder* recorder = nullptr);

}  // namespace heli
