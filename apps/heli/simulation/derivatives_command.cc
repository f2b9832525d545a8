// heli derivatives SCENARIO.yaml [--controller NAME] [--summary FILE.json] [--series FILE.csv]
//                  [--frequency-scales S,S,...] [--set KEY=VALUE ...]
// What the command filter costs: for every virtual-control derivative, the error of the
// command-filter estimate and of the analytic derivative against the exact derivative
// along the trajectory (runtime/derivative_study.h), over a sweep of filter natural
// frequencies, and the closed-loop tracking with each source.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "runtime/atomic_file.h"
#include "runtime/backstepping_controller.h"
#include "runtime/derivative_study.h"
#include "runtime/errors.h"
#include "runtime/flight_log_writer.h"

namespace heli {
namespace cli {
namespace {

using Json = nlohmann::ordered_json;

struct DerivativeArgs {
  std::string scenario;
  std::string controller = "backstepping";
  std::string summary;
  std::string series;
  std::vector<double> frequency_scales{0.25, 0.5, 1.0, 2.0};
  std::vector<std::string> overrides;
};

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
    errors[kVirtualControlDerivativeNames[d]] = {{"filter", ErrorJson(run.filter[d])},
                                                 {"analytic", ErrorJson(run.analytic[d])}};
  }
  j["derivative_errors"] = errors;
  return j;
}

void PrintRun(const char* title, const DerivativeRun& run) {
  std::printf("\n%s: position rms %.4f m (max %.4f m), yaw rms %.4f rad%s\n", title,
              run.result.metrics.rms_position_error_m, run.result.metrics.max_position_error_m,
              run.result.metrics.rms_yaw_error_rad, run.result.diverged ? "  DIVERGED" : "");
  std::printf("  %-14s %12s %12s %10s   %12s %12s %10s\n", "derivative", "filter rms", "filter max", "relative",
              "analytic rms", "analytic max", "relative");
  for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
    const DerivativeError &f = run.filter[d], &a = run.analytic[d];
    std::printf("  %-14s %12.4g %12.4g %10.4f   %12.4g %12.4g %10.4f\n", kVirtualControlDerivativeNames[d], f.rms,
                f.max, f.relative, a.rms, a.max, a.relative);
  }
}

void Run(const DerivativeArgs& args) {
  const Scenario scenario = LoadScenario(args.scenario, args.overrides);
  for (const double s : args.frequency_scales) {
    if (!(s > 0.0)) throw InputError("--frequency-scales: each scale must be > 0");
  }
  const bool series = !args.series.empty();
  std::fprintf(stderr, "derivative study of %s with %s: %zu runs...\n", scenario.name.c_str(), args.controller.c_str(),
               2 + args.frequency_scales.size());
  const DerivativeStudy study = StudyDerivatives(scenario, args.controller, args.frequency_scales, series);
  const auto base = MakeScenarioController(scenario, args.controller);
  const auto& settings = static_cast<const BacksteppingController&>(*base).settings();

  std::printf(
      "Virtual-control derivatives of %s: estimates against the exact derivative along the trajectory,\n"
      "window %.2f-%.2f s (relative = rms error / rms exact derivative)\n",
      scenario.name.c_str(), scenario.simulation.metrics_start_s, scenario.simulation.metrics_end_s);
  PrintRun("Flown with the filter source", study.filter_run);
  PrintRun("Flown with the analytic source", study.analytic_run);
  std::printf("\nFilter natural-frequency sweep (filter source; relative error of the filter estimate)\n");
  std::printf("  %6s %10s %10s %10s", "scale", "wn_V", "wn_R", "wn_psi");
  for (const char* name : kVirtualControlDerivativeNames) std::printf(" %13s", name);
  std::printf(" %10s %10s\n", "pos rms m", "yaw rms");
  for (const DerivativeRun& run : study.frequency_sweep) {
    const double s = run.filter_frequency_scale;
    std::printf("  %6.3g %10.4g %10.4g %10.4g", s, s * settings.filter_v.natural_frequency_rad_s,
                s * settings.filter_r.natural_frequency_rad_s, s * settings.filter_psi.natural_frequency_rad_s);
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) std::printf(" %13.4f", run.filter[d].relative);
    std::printf(" %10.4f %10.4f%s\n", run.result.metrics.rms_position_error_m, run.result.metrics.rms_yaw_error_rad,
                run.result.diverged ? " DIVERGED" : "");
  }

  Json out;
  out["scenario"] = scenario.name;
  out["controller"] = args.controller;
  out["metrics_window"] = {{"start_s", scenario.simulation.metrics_start_s},
                           {"end_s", scenario.simulation.metrics_end_s}};
  out["filter_natural_frequencies_rad_s"] = {{"alpha_v", settings.filter_v.natural_frequency_rad_s},
                                             {"alpha_r", settings.filter_r.natural_frequency_rad_s},
                                             {"alpha_psi", settings.filter_psi.natural_frequency_rad_s}};
  out["filter_run"] = RunJson(study.filter_run);
  out["analytic_run"] = RunJson(study.analytic_run);
  Json sweep = Json::array();
  for (const DerivativeRun& run : study.frequency_sweep) sweep.push_back(RunJson(run));
  out["frequency_sweep"] = sweep;
  if (!args.summary.empty()) WriteFileAtomically(args.summary, out.dump(2) + "\n");
  if (series) {
    AtomicFileWriter writer(args.series);
    std::ostream& s = writer.stream();
    s << "# heli derivative series\n# scenario: " << scenario.name << "\ntime[s]";
    for (const char* source : {"filter_run", "analytic_run"}) {
      for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
        for (const char* kind : {"exact", "filter", "analytic"}) {
          s << "," << source << "_" << kVirtualControlDerivativeNames[d] << "_" << kind;
        }
      }
    }
    s << "\n";
    const size_t n = std::min(study.filter_run.time.size(), study.analytic_run.time.size());
    for (size_t k = 0; k < n; ++k) {
      s << FormatDouble(study.filter_run.time[k]);
      for (const DerivativeRun* run : {&study.filter_run, &study.analytic_run}) {
        for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
          s << "," << FormatDouble(run->exact[d][k]) << "," << FormatDouble(run->filter_series[d][k]) << ","
            << FormatDouble(run->analytic_series[d][k]);
        }
      }
      s << "\n";
    }
    writer.Commit();
  }
}

}  // namespace

void AddDerivativesCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "derivatives", "Accuracy of command-filter and analytic virtual-control derivatives against the exact ones");
  auto args = std::make_shared<DerivativeArgs>();
  command->add_option("scenario", args->scenario, "scenario file (YAML)")->required();
  command->add_option("--controller", args->controller, "backstepping controller")->capture_default_str();
  command->add_option("--summary", args->summary, "write the results (JSON)");
  command->add_option("--series", args->series, "write the derivative time series (CSV) for plotting");
  command
      ->add_option("--frequency-scales", args->frequency_scales,
                   "factors on the filters' natural frequencies for the sweep")
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--set", args->overrides, "override a scenario field: KEY=VALUE, repeatable");
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
