#include "runtime/campaign/derivative_study.h"

#include <cmath>
#include <memory>

#include "runtime/common/errors.h"
#include "runtime/control/backstepping_controller.h"

namespace heli {

const char* const kVirtualControlDerivativeNames[kNumVirtualControlDerivatives] = {
    "alpha_v_north", "alpha_v_east", "alpha_r_p", "alpha_r_q", "alpha_psi"};
const DerivativeSource kDerivativeSourcesStudied[kNumDerivativeSources] = {
    DerivativeSource::kFilter, DerivativeSource::kAnalytic, DerivativeSource::kModel};
static_assert(static_cast<int>(DerivativeSource::kFilter) == 0 && static_cast<int>(DerivativeSource::kAnalytic) == 1 &&
                  static_cast<int>(DerivativeSource::kModel) == 2,
              "DerivativeRun::error indexes the estimates by DerivativeSource");

namespace {

// Accumulates the derivative errors from the controller's log columns.
class DerivativeRecorder : public FlightRecorder {
 public:
  DerivativeRecorder(const Controller& controller, double start_s, double end_s, bool keep_series, DerivativeRun* run)
      : start_s_(start_s), end_s_(end_s), keep_(keep_series), run_(run) {
    // SimulationOptions() spelt out: with the default argument `= {}` alone, clang 14 left
    // std::vector<ExcitationSignal>::vector() undefined (a link error of the sanitizer build).
    const std::vector<LogChannel> columns = FlightLogColumns(controller, SimulationOptions());
    auto find = [&](const std::string& name) {
      for (size_t i = 0; i < columns.size(); ++i) {
        if (columns[i].name == name) return static_cast<int>(i);
      }
      throw InputError("controller " + controller.name() + " does not log " + name +
                       " (the derivative study needs the backstepping controller)");
    };
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
      const std::string base = kVirtualControlDerivativeNames[d];
      exact_column_[d] = find(base + "_dot_exact");
      for (int k = 0; k < kNumDerivativeSources; ++k) {
        columns_[k][d] = find(base + "_dot_" + DerivativeSourceToString(kDerivativeSourcesStudied[k]));
      }
    }
    run_->exact.assign(kNumVirtualControlDerivatives, {});
    for (auto& series : run_->series) series.assign(kNumVirtualControlDerivatives, {});
  }

  void Record(const std::vector<double>& row) override {
    const double t = row[0];
    if (keep_) run_->time.push_back(t);
    const bool in_window = t >= start_s_ - 1e-9 && t <= end_s_ + 1e-9;
    if (in_window) ++count_;
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
      const double exact = row[exact_column_[d]];
      if (keep_) run_->exact[d].push_back(exact);
      if (in_window) exact2_[d] += exact * exact;
      for (int k = 0; k < kNumDerivativeSources; ++k) {
        const double estimate = row[columns_[k][d]];
        if (keep_) run_->series[k][d].push_back(estimate);
        if (!in_window) continue;
        const double error = estimate - exact;
        sum2_[k][d] += error * error;
        run_->errors[k][d].max = std::max(run_->errors[k][d].max, std::abs(error));
      }
    }
  }

  void Finish() {
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
      const double exact_rms = count_ > 0 ? std::sqrt(exact2_[d] / count_) : 0.0;
      for (int k = 0; k < kNumDerivativeSources; ++k) {
        DerivativeError& error = run_->errors[k][d];
        error.rms = count_ > 0 ? std::sqrt(sum2_[k][d] / count_) : 0.0;
        error.relative = exact_rms > 0.0 ? error.rms / exact_rms : 0.0;
      }
    }
  }

 private:
  double start_s_, end_s_;
  bool keep_;
  DerivativeRun* run_;
  int exact_column_[kNumVirtualControlDerivatives] = {};
  int columns_[kNumDerivativeSources][kNumVirtualControlDerivatives] = {};
  double exact2_[kNumVirtualControlDerivatives] = {};
  double sum2_[kNumDerivativeSources][kNumVirtualControlDerivatives] = {};
  long count_ = 0;
};

using Json = nlohmann::ordered_json;

Json ErrorJson(const DerivativeError& e) { return {{"rms", e.rms}, {"max", e.max}, {"relative", e.relative}}; }

Json RunJson(const DerivativeRun& run) {
  Json j;
  j["derivatives"] = DerivativeSourceToString(run.derivatives);
  j["filter_frequency_scale"] = run.filter_frequency_scale;
  j["diverged"] = run.result.diverged;
  j["rms_position_error_m"] = run.result.metrics.rms_position_error_m;
  j["max_position_error_m"] = run.result.metrics.max_position_error_m;
  j["rms_yaw_error_rad"] = run.result.metrics.rms_yaw_error_rad;
  j["max_yaw_error_rad"] = run.result.metrics.max_yaw_error_rad;
  Json errors;
  for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
    Json by_source;
    for (const DerivativeSource source : kDerivativeSourcesStudied) {
      by_source[DerivativeSourceToString(source)] = ErrorJson(run.error(source, d));
    }
    errors[kVirtualControlDerivativeNames[d]] = by_source;
  }
  j["derivative_errors"] = errors;
  return j;
}

}  // namespace

DerivativeRun RunDerivativeCase(const Scenario& base, const std::string& controller_name, DerivativeSource derivatives,
                                double frequency_scale, bool keep_series) {
  Scenario scenario = base;
  scenario.derivatives = derivatives;
  const std::unique_ptr<Controller> made = MakeScenarioController(scenario, controller_name);
  const auto* backstepping = dynamic_cast<const BacksteppingController*>(made.get());
  if (backstepping == nullptr) {
    throw InputError("controller " + made->name() + ": the derivative study needs a backstepping controller");
  }
  BacksteppingSettings settings = backstepping->settings();
  for (CommandFilterOptions* f : {&settings.filter_v, &settings.filter_r, &settings.filter_psi}) {
    f->natural_frequency_rad_s *= frequency_scale;
  }
  const BacksteppingController controller(settings);
  DerivativeRun run;
  run.derivatives = derivatives;
  run.filter_frequency_scale = frequency_scale;
  DerivativeRecorder recorder(controller, scenario.simulation.metrics_start_s, scenario.simulation.metrics_end_s,
                              keep_series, &run);
  run.result = SimulateScenario(scenario, controller, &recorder);
  recorder.Finish();
  return run;
}

DerivativeStudy StudyDerivatives(const Scenario& scenario, const std::string& controller,
                                 const std::vector<double>& frequency_scales, bool keep_series) {
  for (const double s : frequency_scales) {
    if (!(s > 0.0)) throw InputError("--frequency-scales: each scale must be > 0");
  }
  DerivativeStudy study;
  for (int k = 0; k < kNumDerivativeSources; ++k) {
    study.runs[k] = RunDerivativeCase(scenario, controller, kDerivativeSourcesStudied[k], 1.0, keep_series);
  }
  for (const double scale : frequency_scales) {
    study.frequency_sweep.push_back(RunDerivativeCase(scenario, controller, DerivativeSource::kFilter, scale, false));
  }
  return study;
}

Json DerivativeStudyJson(const Scenario& scenario, const std::string& controller, const DerivativeStudy& study) {
  const std::unique_ptr<Controller> made = MakeScenarioController(scenario, controller);
  const auto* backstepping = dynamic_cast<const BacksteppingController*>(made.get());
  if (backstepping == nullptr) {
    throw InputError("controller " + made->name() + ": the derivative study needs a backstepping controller");
  }
  const BacksteppingSettings& settings = backstepping->settings();
  Json out;
  out["scenario"] = scenario.name;
  out["controller"] = controller;
  out["metrics_window"] = {{"start_s", scenario.simulation.metrics_start_s},
                           {"end_s", scenario.simulation.metrics_end_s}};
  out["filter_natural_frequencies_rad_s"] = {{"alpha_v", settings.filter_v.natural_frequency_rad_s},
                                             {"alpha_r", settings.filter_r.natural_frequency_rad_s},
                                             {"alpha_psi", settings.filter_psi.natural_frequency_rad_s}};
  for (const DerivativeRun& run : study.runs) {
    out[std::string(DerivativeSourceToString(run.derivatives)) + "_run"] = RunJson(run);
  }
  Json sweep = Json::array();
  for (const DerivativeRun& run : study.frequency_sweep) sweep.push_back(RunJson(run));
  out["frequency_sweep"] = sweep;
  return out;
}

}  // namespace heli
