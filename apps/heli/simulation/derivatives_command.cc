// heli derivatives SCENARIO.yaml [--controller NAME] [--summary FILE.json] [--series FILE.csv]
//                  [--frequency-scales S,S,...] [--set KEY=VALUE ...]
// What the command filter costs: for every virtual-control derivative, the error of the
// command-filter estimate, of the analytic (design-model) derivative and of the derivative
// along the full model against the exact derivative along the trajectory
// (runtime/campaign/derivative_study.h), over a sweep of filter natural frequencies, and the
// closed-loop tracking flown with each source.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "runtime/campaign/derivative_study.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/control/backstepping_controller.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace cli {
namespace {

struct DerivativeArgs {
  std::string scenario;
  std::string controller = "backstepping";
  std::string summary;
  std::string series;
  std::vector<double> frequency_scales{0.25, 0.5, 1.0, 2.0};
  std::vector<std::string> overrides;
};

void PrintRun(const DerivativeRun& run) {
  std::printf(
      "\nFlown with the %s source: position rms %.4f m (max %.4f m), yaw rms %.4f rad%s\n",
      DerivativeSourceToString(run.derivatives), run.result.metrics.rms_position_error_m,
      run.result.metrics.max_position_error_m, run.result.metrics.rms_yaw_error_rad,
      run.result.diverged ? ("  DIVERGED at " + FormatDouble(run.result.divergence_time_s) + " s").c_str() : "");
  std::printf("  %-14s", "derivative");
  for (const DerivativeSource source : kDerivativeSourcesStudied) {
    const std::string name = DerivativeSourceToString(source);
    std::printf(" %12s %12s %9s ", (name + " rms").c_str(), (name + " max").c_str(), "relative");
  }
  std::printf("\n");
  for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
    std::printf("  %-14s", kVirtualControlDerivativeNames[d]);
    for (const DerivativeSource source : kDerivativeSourcesStudied) {
      const DerivativeError& e = run.error(source, d);
      std::printf(" %12.4g %12.4g %9.4f ", e.rms, e.max, e.relative);
    }
    std::printf("\n");
  }
}

void Run(const DerivativeArgs& args) {
  const Scenario scenario = LoadScenario(args.scenario, args.overrides);
  // Both outputs are checked before the runs and written after them, both or neither.
  CommandOutputs output_files({args.scenario});
  std::ostream* summary_file = output_files.File("--summary", args.summary);
  std::ostream* series_file = output_files.File("--series", args.series);
  const bool series = !args.series.empty();
  std::fprintf(stderr, "derivative study of %s with %s: %zu runs...\n", scenario.name.c_str(), args.controller.c_str(),
               kNumDerivativeSources + args.frequency_scales.size());
  const DerivativeStudy study = StudyDerivatives(scenario, args.controller, args.frequency_scales, series);
  const auto base = MakeScenarioController(scenario, args.controller);
  const auto& settings = static_cast<const BacksteppingController&>(*base).settings();

  std::printf(
      "Virtual-control derivatives of %s: estimates against the exact derivative along the trajectory,\n"
      "window %.2f-%.2f s (relative = rms error / rms exact derivative)\n",
      scenario.name.c_str(), scenario.simulation.metrics_start_s, scenario.simulation.metrics_end_s);
  for (const DerivativeRun& run : study.runs) PrintRun(run);
  std::printf("\nFilter natural-frequency sweep (filter source; relative error of the filter estimate)\n");
  std::printf("  %6s %10s %10s %10s", "scale", "wn_V", "wn_R", "wn_psi");
  for (const char* name : kVirtualControlDerivativeNames) std::printf(" %13s", name);
  std::printf(" %10s %10s\n", "pos rms m", "yaw rms");
  for (const DerivativeRun& run : study.frequency_sweep) {
    const double s = run.filter_frequency_scale;
    std::printf("  %6.3g %10.4g %10.4g %10.4g", s, s * settings.filter_v.natural_frequency_rad_s,
                s * settings.filter_r.natural_frequency_rad_s, s * settings.filter_psi.natural_frequency_rad_s);
    for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
      std::printf(" %13.4f", run.error(DerivativeSource::kFilter, d).relative);
    }
    std::printf(" %10.4f %10.4f%s\n", run.result.metrics.rms_position_error_m, run.result.metrics.rms_yaw_error_rad,
                run.result.diverged ? " DIVERGED" : "");
  }

  if (summary_file) *summary_file << JsonText(DerivativeStudyJson(scenario, args.controller, study), 2) << "\n";
  if (series_file) {
    std::ostream& s = *series_file;
    s << "# heli derivative series\n# scenario: " << scenario.name << "\ntime[s]";
    for (const DerivativeRun& run : study.runs) {
      for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
        s << "," << DerivativeSourceToString(run.derivatives) << "_run_" << kVirtualControlDerivativeNames[d]
          << "_exact";
        for (const DerivativeSource source : kDerivativeSourcesStudied) {
          s << "," << DerivativeSourceToString(run.derivatives) << "_run_" << kVirtualControlDerivativeNames[d] << "_"
            << DerivativeSourceToString(source);
        }
      }
    }
    s << "\n";
    size_t n = study.runs[0].time.size();
    for (const DerivativeRun& run : study.runs) n = std::min(n, run.time.size());
    for (size_t k = 0; k < n; ++k) {
      s << FormatDouble(study.runs[0].time[k]);
      for (const DerivativeRun& run : study.runs) {
        for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
          s << "," << FormatDouble(run.exact[d][k]);
          for (int e = 0; e < kNumDerivativeSources; ++e) s << "," << FormatDouble(run.series[e][d][k]);
        }
      }
      s << "\n";
    }
  }
  output_files.Commit();
}

}  // namespace

void AddDerivativesCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "derivatives",
      "Accuracy of command-filter, analytic and full-model virtual-control derivatives against the exact ones");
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
