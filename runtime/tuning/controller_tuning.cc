#include "runtime/tuning/controller_tuning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "runtime/common/errors.h"
#include "runtime/common/parallel_for.h"
#include "runtime/common/text.h"
#include "runtime/simulation/flight_log_writer.h"
#include "runtime/tuning/nelder_mead.h"

namespace heli {
namespace {

// A diverged tuning run costs this plus as much again times the fraction of the run lost:
// worse than any run that flies, and worse the earlier it fails.
constexpr double kDivergencePenalty = 1000.0;
// A failed margin case costs this plus as much again times how badly it failed.
constexpr double kMarginPenalty = 100.0;
// Cost of a candidate whose J is not finite.
constexpr double kNonFiniteCost = 1e6;
// A start on a bound of its interval is moved this fraction of the half-width inside it
// (the tanh map reaches the bounds only at infinity).
constexpr double kInsideBound = 1e-6;

std::string Percent(double fraction) { return FormatNumber(100.0 * fraction, 3) + " %"; }

// The rms over the four inputs of their rms rates [1/s].
double InputRateRms(const TrackingMetrics& m) {
  double sum = 0.0;
  for (const double r : m.rms_input_rate_per_s) sum += r * r;
  return std::sqrt(sum / kNumInputs);
}

// "delta_lat (0.39 Hz, amplitude 0.44, damping 0.03), delta_lon (...)": the oscillating inputs.
std::string DescribeOscillations(const TrackingMetrics& m) {
  std::string text;
  for (int i = 0; i < kNumInputs; ++i) {
    const OscillationFigures& f = m.oscillation[i];
    if (!f.oscillating) continue;
    text += (text.empty() ? "" : ", ") + std::string(plant::input::kInfo[i].name) + " (" +
            FormatNumber(f.frequency_hz, 2) + " Hz, amplitude " + FormatNumber(f.amplitude, 2) + ", damping " +
            FormatNumber(f.damping_ratio, 2) + ")";
  }
  return text;
}

std::string DesignScaleYaml(const std::vector<std::pair<std::string, double>>& scale) {
  std::string text = "{";
  for (size_t i = 0; i < scale.size(); ++i) {
    text += (i ? ", " : "") + scale[i].first + ": " + FormatDouble(scale[i].second);
  }
  return text + "}";
}

}  // namespace

const std::vector<std::string>& MarginNames() {
  static const std::vector<std::string> names = {"loop_gain", "delay", "servos", "sensors_ekf", "design_model"};
  return names;
}

std::vector<MarginCase> MakeMarginCases(const std::vector<std::string>& names, const MarginOptions& o,
                                        const Scenario& base) {
  std::vector<MarginCase> cases;
  for (const std::string& name : names) {
    if (name == "loop_gain") {
      cases.push_back({name,
                       "loop gain x" + FormatNumber(o.loop_gain) + " at the plant input",
                       {"simulation.loop_gain=" + FormatDouble(o.loop_gain)}});
    } else if (name == "delay") {
      cases.push_back({name,
                       "+" + FormatNumber(1e3 * o.delay_s) + " ms input delay",
                       {"simulation.input_delay_s=" + FormatDouble(base.simulation.input_delay_s + o.delay_s)}});
    } else if (name == "servos") {
      cases.push_back({name, "servos " + o.actuator_preset, {"actuators.preset=" + o.actuator_preset}});
    } else if (name == "sensors_ekf") {
      cases.push_back({name,
                       "sensors " + o.sensor_preset + " and the EKF",
                       {"sensors.preset=" + o.sensor_preset, "estimator.type=ekf"}});
    } else if (name == "design_model") {
      if (o.design_parameter_scale.empty()) throw InputError("margin design_model: no design_parameter_scale given");
      cases.push_back({name,
                       "design model " + DesignScaleYaml(o.design_parameter_scale),
                       {"controller.design_parameter_scale=" + DesignScaleYaml(o.design_parameter_scale)}});
    } else {
      throw InputError("unknown margin '" + name + "' (known: " + JoinNames(MarginNames()) + ")");
    }
  }
  return cases;
}

bool HasIdealLoop(const Scenario& s) {
  const SimulationOptions& o = s.simulation;
  return o.actuators.ideal() && o.input_delay_s == 0.0 && !o.estimation.active() && o.loop_gain == 1.0 &&
         s.design_parameters.values == s.parameters.values;
}

void CheckTuningOptions(const TuningOptions& o) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("tune: " + what);
  };
  require(o.max_evaluations >= 1 && o.max_evaluations <= 1000000, "evaluations must be in [1, 1e6]");
  require(std::isfinite(o.yaw_weight_m_per_rad) && o.yaw_weight_m_per_rad >= 0.0,
          "the yaw weight must be a finite number >= 0 [m/rad], got " + FormatNumber(o.yaw_weight_m_per_rad));
  require(std::isfinite(o.input_rate_weight_s) && o.input_rate_weight_s >= 0.0,
          "the input-rate weight must be a finite number >= 0 [s], got " + FormatNumber(o.input_rate_weight_s));
  require(std::isfinite(o.saturation_weight) && o.saturation_weight >= 0.0,
          "the saturation weight must be a finite number >= 0, got " + FormatNumber(o.saturation_weight));
  require(std::isfinite(o.oscillation_weight_m) && o.oscillation_weight_m >= 0.0,
          "the oscillation weight must be a finite number >= 0 [m], got " + FormatNumber(o.oscillation_weight_m));
  require(o.max_saturated_fraction >= 0.0 && o.max_saturated_fraction <= 1.0,
          "the saturated-fraction limit must be in [0, 1], got " + FormatNumber(o.max_saturated_fraction));
  require(
      o.margin_max_saturated_fraction >= 0.0 && o.margin_max_saturated_fraction <= 1.0,
      "the margin saturated-fraction limit must be in [0, 1], got " + FormatNumber(o.margin_max_saturated_fraction));
  require(std::isfinite(o.gain_range) && o.gain_range > 1.0,
          "the gain range must be a finite number > 1 (each gain within [start / range, start x range]), got " +
              FormatNumber(o.gain_range));
  require(std::isfinite(o.initial_step) && o.initial_step > 0.0, "the initial step must be > 0");
  require(o.jobs >= 0 && o.jobs <= kMaxJobs, "jobs must be in [0, " + std::to_string(kMaxJobs) + "]");
}

GainSearchSpace::GainSearchSpace(const std::vector<TunableGain>& gains, const ControllerGains& start, double gain_range)
    : gains_(gains) {
  for (const TunableGain& g : gains_) {
    const std::string& first = g.keys.front();
    const double value = start.Number(first);
    for (const std::string& key : g.keys) {
      if (start.Number(key) != value) {
        throw InputError(start.Where(key) + ": " + start.KeyPath(key) + ": " + FormatDouble(start.Number(key)) +
                         " differs from " + first + " = " + FormatDouble(value) + ", and the tuner gives the group " +
                         g.name + " (" + JoinNames(g.keys) + ") one value");
      }
    }
    if (!(value >= g.lower && value <= g.upper) || (g.log_scale && !(value > 0.0))) {
      throw InputError(start.Where(first) + ": " + start.KeyPath(first) + ": start value " + FormatDouble(value) +
                       " is outside the tunable range [" + FormatNumber(g.lower) + ", " + FormatNumber(g.upper) + "]");
    }
    double lo = g.lower, hi = g.upper, t0 = value;
    if (g.log_scale) {
      lo = std::max(std::log(g.lower), std::log(value) - std::log(gain_range));
      hi = std::min(std::log(g.upper), std::log(value) + std::log(gain_range));
      t0 = std::log(value);
    }
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const double p = std::clamp((t0 - mid) / half, -1.0 + kInsideBound, 1.0 - kInsideBound);
    start_.push_back(value);
    mid_.push_back(mid);
    half_.push_back(half);
    offset_.push_back(std::atanh(p));
  }
}

std::vector<double> GainSearchSpace::ValuesAt(const Eigen::VectorXd& x) const {
  std::vector<double> values(gains_.size());
  for (size_t i = 0; i < gains_.size(); ++i) {
    // Log scale: x in log units (0.3 is a factor 1.35 near the start); linear: in half-widths.
    const double scaled = gains_[i].log_scale ? x(i) / half_[i] : x(i);
    const double t = mid_[i] + half_[i] * std::tanh(scaled + offset_[i]);
    values[i] = gains_[i].log_scale ? std::exp(t) : t;
  }
  return values;
}

double GainSearchSpace::lower(int i) const {
  const double t = mid_[i] - half_[i];
  return gains_[i].log_scale ? std::exp(t) : t;
}

double GainSearchSpace::upper(int i) const {
  const double t = mid_[i] + half_[i];
  return gains_[i].log_scale ? std::exp(t) : t;
}

ControllerGains GainSearchSpace::Apply(const ControllerGains& base, const std::vector<double>& values) const {
  ControllerGains gains = base;
  for (size_t i = 0; i < gains_.size(); ++i) {
    for (const std::string& key : gains_[i].keys) gains = gains.WithNumber(key, values[i], "the tuner's candidate");
  }
  return gains;
}

TuningProblem::TuningProblem(const std::string& controller, const std::vector<TunableGain>& tunable,
                             const std::vector<TuningScenario>& scenarios, const std::vector<std::string>& margin_names,
                             const MarginOptions& margin_options, const TuningOptions& options)
    : controller_(controller), options_(options) {
  CheckTuningOptions(options);
  if (tunable.empty()) {
    throw InputError("controller '" + controller + "' declares no tunable gains (ControllerEntry::tunable_gains)");
  }
  if (scenarios.empty()) throw InputError("tune: no scenario given");
  for (const TuningScenario& t : scenarios) {
    Scenario base = LoadScenario(t.path, t.overrides);
    const std::vector<MarginCase> cases =
        t.fly_margins ? MakeMarginCases(margin_names, margin_options, base) : std::vector<MarginCase>{};
    runs_.push_back({std::move(base), ""});
    for (const MarginCase& c : cases) {
      std::vector<std::string> overrides = t.overrides;
      overrides.insert(overrides.end(), c.overrides.begin(), c.overrides.end());
      runs_.push_back({LoadScenario(t.path, overrides), c.name});
    }
  }
  const ControllerGains start = ScenarioControllerGains(runs_.front().scenario, controller_);
  start_files_ = start.files();
  space_ = std::make_unique<GainSearchSpace>(tunable, start, options.gain_range);
  // Every run builds its controller once here, so that a bad gain is an error now.
  for (const Run& run : runs_) {
    MakeScenarioController(run.scenario, controller_,
                           space_->Apply(ScenarioControllerGains(run.scenario, controller_), space_->start_values()));
  }
}

TuningCaseResult TuningProblem::Score(const Run& run, const SimulationResult& r) const {
  TuningCaseResult c;
  c.scenario = run.scenario.name;
  c.margin = run.margin;
  c.run = r;
  const double duration = run.scenario.simulation.duration_s;
  const double lost = r.diverged && duration > 0.0 ? std::clamp(1.0 - r.divergence_time_s / duration, 0.0, 1.0) : 0.0;
  const double limit = run.margin.empty() ? options_.max_saturated_fraction : options_.margin_max_saturated_fraction;
  c.verdict = "ok";
  if (r.diverged) {
    c.verdict = "diverged at " + FormatNumber(r.divergence_time_s) + " s: " + r.divergence_cause;
  } else if (r.saturated_fraction > limit) {
    c.verdict = "saturated " + Percent(r.saturated_fraction) + " > " + Percent(limit);
  }
  if (run.margin.empty() && !r.diverged && r.metrics.any_oscillation()) {
    c.verdict = (c.verdict == "ok" ? "" : c.verdict + "; ") + "oscillation on " + DescribeOscillations(r.metrics);
  }
  if (run.margin.empty()) {
    c.passed = !r.diverged;
    if (r.diverged) {
      c.cost = kDivergencePenalty * (1.0 + lost);
    } else {
      const TrackingMetrics& m = r.metrics;
      c.cost = m.rms_position_error_m + options_.yaw_weight_m_per_rad * m.rms_yaw_error_rad +
               options_.input_rate_weight_s * InputRateRms(m) +
               options_.saturation_weight * std::max(0.0, r.saturated_fraction - limit) +
               options_.oscillation_weight_m * m.oscillation_excess();
    }
  } else {
    c.passed = !r.diverged && r.saturated_fraction <= limit;
    if (r.diverged) {
      c.cost = kMarginPenalty * (1.0 + lost);
    } else if (!c.passed) {
      c.cost = kMarginPenalty * (1.0 + (r.saturated_fraction - limit));
    }
  }
  return c;
}

TuningEvaluation TuningProblem::Evaluate(const std::vector<double>& values) const {
  // Controllers are built here, one per run, on this thread; only the flights are parallel.
  std::vector<std::unique_ptr<Controller>> controllers;
  for (const Run& run : runs_) {
    controllers.push_back(MakeScenarioController(
        run.scenario, controller_, space_->Apply(ScenarioControllerGains(run.scenario, controller_), values)));
  }
  std::vector<SimulationResult> results(runs_.size());
  ParallelFor(static_cast<int>(runs_.size()), options_.jobs,
              [&](int i) { results[i] = SimulateScenario(runs_[i].scenario, *controllers[i]); });
  TuningEvaluation e;
  for (size_t i = 0; i < runs_.size(); ++i) {
    e.cases.push_back(Score(runs_[i], results[i]));
    e.cost += e.cases.back().cost;
  }
  if (!std::isfinite(e.cost)) e.cost = kNonFiniteCost;
  return e;
}

TuningResult Tune(const TuningProblem& problem, const TuningOptions& options, const TuningProgress& progress) {
  CheckTuningOptions(options);
  const auto started = std::chrono::steady_clock::now();
  const GainSearchSpace& space = problem.space();
  NelderMeadOptions nm;
  nm.max_evaluations = options.max_evaluations;
  nm.initial_step = options.initial_step;
  int count = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  const NelderMeadResult best = MinimiseNelderMead(
      [&](const Eigen::VectorXd& x) {
        const double cost = problem.Evaluate(space.ValuesAt(x)).cost;
        best_cost = std::min(best_cost, cost);
        if (progress) progress(++count, cost, best_cost);
        return cost;
      },
      Eigen::VectorXd::Zero(space.size()), nm);
  TuningResult result;
  result.start_values = space.start_values();
  result.start = problem.Evaluate(result.start_values);
  result.tuned_values = space.ValuesAt(best.minimum);
  result.tuned = problem.Evaluate(result.tuned_values);
  result.evaluations = best.evaluations;
  result.converged = best.converged;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

std::string TunedGainsYaml(const GainSearchSpace& space, const std::vector<double>& values,
                           const std::vector<std::string>& comment) {
  std::ostringstream out;
  for (const std::string& line : comment) out << "# " << line << "\n";
  for (int i = 0; i < space.size(); ++i) {
    const TunableGain& g = space.gains()[i];
    for (const std::string& key : g.keys) {
      out << key << ": " << FormatDouble(values[i]) << "    # start " << FormatNumber(space.start_values()[i])
          << ", searched in [" << FormatNumber(space.lower(i)) << ", " << FormatNumber(space.upper(i)) << "]"
          << (g.log_scale ? "" : " (linear)") << "\n";
    }
  }
  return out.str();
}

}  // namespace heli
