// One tuner for every controller that declares its tunable gains (TunableGain in the
// controller catalog), one rule for all (docs/tuning.md):
//
//   J = sum over the tuning scenarios of
//         rms |P - P_ref| [m] + w_yaw rms |psi error| [rad] + w_rate rms |d u / dt| [1/s]
//         + w_sat max(0, saturated fraction - limit)
//         + w_osc sum over the inputs of the worst window's oscillation excess
//           (A / A_min - 1)+ (1 - zeta / zeta_max)+ (runtime/simulation/oscillation.h)
//       (a diverged run: 1000 + 1000 x the fraction of the run lost)
//     + for every margin case that fails (divergence, or more saturation than the margin
//       limit): 100 + 100 x how badly (the fraction lost, or the saturation over the limit)
//
// Margin cases are the same flight again with one thing made worse, written as scenario
// overrides so that they are loaded and checked like any scenario: the broken-loop gain at
// the plant input doubled (simulation.loop_gain), extra input delay, the typical servos,
// the typical sensors through the EKF, and the design-model errors of the realistic
// presets.  They are flown on the tuning scenarios whose loop is ideal (no actuators,
// delay, sensors or design-model error of their own), or on those named.
//
// The search: Nelder-Mead over one coordinate per tunable gain (a group of keys shares
// one value), each mapped smoothly (tanh) into its bounds intersected, for log-scale gains,
// with [start / gain_range, start x gain_range]; the coordinate is the logarithm of the
// gain (log scale) or the value in half-widths of the bounds (linear), 0 at the start.
// The simulations of one candidate run on `jobs` threads; the results do not depend on
// their number.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/scenario.h"

namespace heli {

// One way of making the loop worse: a name and the scenario overrides that make it.
struct MarginCase {
  std::string name;         // "loop_gain", "delay", "servos", "sensors_ekf", "design_model"
  std::string description;  // "loop gain x2 at the plant input"
  std::vector<std::string> overrides;
};

struct MarginOptions {
  double loop_gain = 2.0;  // 6 dB
  double delay_s = 0.04;   // extra input delay on top of the scenario's (23 degrees at 10 rad/s)
  std::string actuator_preset = "typical_digital_servo";
  std::string sensor_preset = "typical_small_helicopter";
  // The design-model errors (controller.design_parameter_scale), as the realistic presets.
  std::vector<std::pair<std::string, double>> design_parameter_scale;
};

// Margin names, in the order they are flown.
const std::vector<std::string>& MarginNames();

// The margin cases `names` (a subset of MarginNames()) of `base` (its input delay is the
// one the extra delay adds to).  Throws InputError for an unknown name.
std::vector<MarginCase> MakeMarginCases(const std::vector<std::string>& names, const MarginOptions& options,
                                        const Scenario& base);

// True if the scenario's loop is ideal: no actuators, delay, sensors, estimator, design-model
// error or loop gain of its own (margins are flown on such scenarios by default).
bool HasIdealLoop(const Scenario& scenario);

struct TuningOptions {
  int max_evaluations = 400;
  double yaw_weight_m_per_rad = 1.0;
  double input_rate_weight_s = 0.1;
  double saturation_weight = 100.0;      // per unit of saturated fraction above the limit
  double max_saturated_fraction = 0.01;  // tuning scenarios
  // Per unit of oscillation excess (runtime/simulation/oscillation.h), summed over the inputs, in
  // the tuning scenarios [m]: an oscillating input costs what it shows, more the larger and
  // the less damped (an amplitude of 0.2 at damping 0 costs as 1 m of rms position error).
  double oscillation_weight_m = 1.0;
  double margin_max_saturated_fraction = 0.05;  // margin cases: above it the case fails
  double gain_range = 5.0;                      // > 1; log-scale gains stay in [start / r, start r]
  double initial_step = 0.3;                    // Nelder-Mead simplex edge, in coordinates
  int jobs = 1;                                 // threads for one candidate's simulations (0: every core)
};

// Throws InputError for a weight, limit or range that is not finite or out of range.
void CheckTuningOptions(const TuningOptions& options);

// A tuning scenario: a file and the overrides it is loaded with; margins flown or not.
struct TuningScenario {
  std::string path;
  std::vector<std::string> overrides;
  bool fly_margins = false;
};

// The free coordinates of a tuning and the gains they give.
class GainSearchSpace {
 public:
  // Start values from `start` (the first scenario's gains); throws InputError if a key is
  // missing, a group's keys differ at the start, a start lies outside its bounds, or a
  // log-scale gain is not positive.
  GainSearchSpace(const std::vector<TunableGain>& gains, const ControllerGains& start, double gain_range);

  int size() const { return static_cast<int>(gains_.size()); }
  const std::vector<TunableGain>& gains() const { return gains_; }
  const std::vector<double>& start_values() const { return start_; }
  // Value of each tunable gain at coordinates x (x = 0: the start; inside the bounds always).
  std::vector<double> ValuesAt(const Eigen::VectorXd& x) const;
  // `base` with every key of every tunable gain set to its value.
  ControllerGains Apply(const ControllerGains& base, const std::vector<double>& values) const;
  // The interval searched, in the gain's unit.
  double lower(int i) const;
  double upper(int i) const;

 private:
  std::vector<TunableGain> gains_;
  std::vector<double> start_;
  std::vector<double> mid_, half_, offset_;  // in the transformed (log or linear) space
};

// One simulation of a candidate: a tuning scenario as given, or one of its margin cases.
struct TuningCaseResult {
  std::string scenario;  // the scenario's name
  std::string margin;    // empty: the scenario as given (nominal)
  SimulationResult run;
  double cost = 0.0;   // its term of J
  bool passed = true;  // margin cases: no divergence and saturation within the limit
  // "ok", "diverged at 12.3 s: <cause>", "saturated 7.2 % > 5 %",
  // "oscillation on delta_lat (0.39 Hz, amplitude 0.44, damping 0.03)"
  // (a nominal run; margin cases fail on divergence and saturation only).
  std::string verdict;
};

struct TuningEvaluation {
  double cost = 0.0;
  std::vector<TuningCaseResult> cases;
};

// The tuning problem: a controller, the scenarios (each loaded with its overrides and, if it
// flies margins, once more per margin case), and the rule.
class TuningProblem {
 public:
  // `tunable`: the controller's declared gains (FindController(name).tunable_gains).
  // Throws InputError for a controller without tunable gains, bad options, a scenario that
  // does not load or lacks a gain, or an unknown margin name.
  TuningProblem(const std::string& controller, const std::vector<TunableGain>& tunable,
                const std::vector<TuningScenario>& scenarios, const std::vector<std::string>& margin_names,
                const MarginOptions& margin_options, const TuningOptions& options);

  const GainSearchSpace& space() const { return *space_; }
  const std::string& controller() const { return controller_; }
  int simulations_per_candidate() const { return static_cast<int>(runs_.size()); }
  // Where the start gains came from (the first scenario's gains files).
  const std::vector<std::string>& start_files() const { return start_files_; }

  // J and every case of the candidate with these tunable-gain values.
  TuningEvaluation Evaluate(const std::vector<double>& values) const;

 private:
  struct Run {
    Scenario scenario;
    std::string margin;
  };
  TuningCaseResult Score(const Run& run, const SimulationResult& result) const;

  std::string controller_;
  TuningOptions options_;
  std::vector<Run> runs_;
  std::vector<std::string> start_files_;
  std::unique_ptr<GainSearchSpace> space_;
};

struct TuningResult {
  std::vector<double> start_values, tuned_values;
  TuningEvaluation start, tuned;
  int evaluations = 0;  // candidates evaluated by the search (each is simulations_per_candidate runs)
  bool converged = false;
  double wall_time_s = 0.0;
};

// Called after each candidate: its number (from 1), its J and the best J so far.
using TuningProgress = std::function<void(int evaluation, double cost, double best)>;

// Minimises J from the start gains within options.max_evaluations candidates.
TuningResult Tune(const TuningProblem& problem, const TuningOptions& options, const TuningProgress& progress = {});

// The tuned gains as a gains file to layer on the start files (only the tuned keys), with
// `comment` lines at the top.
std::string TunedGainsYaml(const GainSearchSpace& space, const std::vector<double>& values,
                           const std::vector<std::string>& comment);

}  // namespace heli
