#include "runtime/derivative_study.h"

#include <cmath>
#include <memory>

#include "runtime/backstepping_controller.h"
#include "runtime/errors.h"

namespace heli {

const char* const kVirtualControlDerivativeNames[kNumVirtualControlDerivatives] = {
    "alpha_v_north", "alpha_v_east", "alpha_r_p", "alpha_r_q", "alpha_psi"};

namespace {

// Accumulates the derivative errors from the controller's log columns.
class DerivativeRecorder : public FlightRecorder {
 public:
  DerivativeRecorder(const Controller& controller, double start_s, double end_s, bool keep_series, DerivativeRun* run)
      : start_s_(start_s), end_s_(end_s), keep_(keep_series), run_(run) {
    const std::vector<LogChannel> columns = FlightLogColumns(controller);
    auto find = [&](const std::string& name) {
      for (size_t i = 0; i < columns.size(); ++i) {
        if (columns[i].name == name) return static_cast<int>(i);
      }
      throw InputError("controller " + controller.name() + " does not log " + name +
                       " (the derivative study needs the backstepping controller)");
    };
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
      const std::string base = kVirtualControlDerivativeNames[d];
      columns_[d][0] = find(base + "_dot_exact");
      columns_[d][1] = find(base + "_dot_filter");
      columns_[d][2] = find(base + "_dot_analytic");
    }
    run_->exact.assign(kNumVirtualControlDerivatives, {});
    run_->filter_series.assign(kNumVirtualControlDerivatives, {});
    run_->analytic_series.assign(kNumVirtualControlDerivatives, {});
  }

  void Record(const std::vector<double>& row) override {
    const double t = row[0];
    if (keep_) run_->time.push_back(t);
    const bool in_window = t >= start_s_ - 1e-9 && t <= end_s_ + 1e-9;
    if (in_window) ++count_;
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
      const double exact = row[columns_[d][0]], filter = row[columns_[d][1]], analytic = row[columns_[d][2]];
      if (keep_) {
        run_->exact[d].push_back(exact);
        run_->filter_series[d].push_back(filter);
        run_->analytic_series[d].push_back(analytic);
      }
      if (!in_window) continue;
      exact2_[d] += exact * exact;
      Accumulate(filter - exact, &filter_sum2_[d], &run_->filter[d].max);
      Accumulate(analytic - exact, &analytic_sum2_[d], &run_->analytic[d].max);
    }
  }

  void Finish() {
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
      const double exact_rms = count_ > 0 ? std::sqrt(exact2_[d] / count_) : 0.0;
      for (auto [error, sum2] : {std::pair<DerivativeError*, double>{&run_->filter[d], filter_sum2_[d]},
                                 {&run_->analytic[d], analytic_sum2_[d]}}) {
        error->rms = count_ > 0 ? std::sqrt(sum2 / count_) : 0.0;
        error->relative = exact_rms > 0.0 ? error->rms / exact_rms : 0.0;
      }
    }
  }

 private:
  static void Accumulate(double error, double* sum2, double* max) {
    *sum2 += error * error;
    *max = std::max(*max, std::abs(error));
  }
  double start_s_, end_s_;
  bool keep_;
  DerivativeRun* run_;
  int columns_[kNumVirtualControlDerivatives][3] = {};
  double exact2_[kNumVirtualControlDerivatives] = {}, filter_sum2_[kNumVirtualControlDerivatives] = {},
         analytic_sum2_[kNumVirtualControlDerivatives] = {};
  long count_ = 0;
};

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
  DerivativeStudy study;
  study.filter_run = RunDerivativeCase(scenario, controller, DerivativeSource::kFilter, 1.0, keep_series);
  study.analytic_run = RunDerivativeCase(scenario, controller, DerivativeSource::kAnalytic, 1.0, keep_series);
  for (const double scale : frequency_scales) {
    study.frequency_sweep.push_back(RunDerivativeCase(scenario, controller, DerivativeSource::kFilter, scale, false));
  }
  return study;
}

}  // namespace heli
