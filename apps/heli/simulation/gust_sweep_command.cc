// heli gust-sweep SCENARIO.yaml --controller NAME --from A --to B --step S [--json FILE]
//                 [--set KEY=VALUE ...] [--jobs N] [--max-position-error M] [--max-yaw-error R]
// Runs a scenario with its gust (wind.gust) at each magnitude from A to B, on all cores
// (a campaign with a grid over wind.gust.magnitude: runtime/campaign/campaign.h), and reports per magnitude the
// tracking errors and divergence, and the largest magnitude up to which every run met the tracking criterion: no
// divergence, max position error <= M and max yaw error <= R over the scenario's metrics window.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "apps/heli/identification/cli_support.h"
#include "apps/heli/simulation/run_summary.h"
#include "runtime/campaign/campaign.h"
#include "runtime/common/errors.h"
#include "runtime/common/parallel_for.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"
#include "runtime/scenario/scenario.h"
#include "runtime/scenario/simulation_summary.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace cli {
namespace {

struct SweepArgs {
  std::string scenario;
  std::string controller;
  double from = 0.0, to = 20.0, step = 1.0;
  std::string json;
  std::vector<std::string> overrides;
  int jobs = 0;
  double max_position_error_m = 3.0;
  double max_yaw_error_rad = 0.35;
};

struct Run {
  double magnitude = 0.0;
  Scenario scenario;
  SimulationResult result;
  bool passed = false;
};

// The sweep as a campaign: one sample per grid point of wind.gust.magnitude, the
// scenario's controller or --controller, --set as the campaign's overrides.
CampaignSpec SweepCampaign(const SweepArgs& args, const Scenario& base) {
  CampaignSpec spec;
  spec.path = "gust-sweep";
  spec.name = "gust-sweep";
  spec.scenarios = {args.scenario};
  spec.scenarios_as_written = {args.scenario};
  const std::string controller = args.controller.empty() ? base.controller_name : args.controller;
  spec.controllers = {{controller, controller, {}}};
  spec.samples = 1;
  spec.overrides = args.overrides;
  CampaignDispersion magnitude;
  magnitude.key = "wind.gust.magnitude";
  magnitude.location = "gust-sweep --from/--to/--step";
  magnitude.distribution = MakeGrid(args.from, args.to, args.step, magnitude.location);
  spec.dispersions = {magnitude};
  return spec;
}

// Flies the runs on `args.jobs` threads (0: one per core), printing each as it ends.
std::vector<Run> FlyRuns(const SweepArgs& args, const Campaign& campaign) {
  std::vector<Run> runs(campaign.runs());
  const std::vector<double>& magnitudes = campaign.spec().dispersions[0].distribution.numbers;
  std::vector<std::int64_t> indices;
  for (std::int64_t i = 0; i < campaign.runs(); ++i) indices.push_back(i);
  std::vector<std::string> errors(runs.size());
  int done = 0;
  heli::FlyRuns(campaign, indices, args.jobs, [&](const RunOutcome& outcome) {
    Run& run = runs[outcome.record.run];
    run.magnitude = magnitudes[campaign.Key(outcome.record.run).sample];
    if (outcome.result == nullptr) {
      errors[outcome.record.run] = outcome.record.cause;
      return;
    }
    run.scenario = *outcome.scenario;
    run.result = *outcome.result;
    const TrackingMetrics& m = run.result.metrics;
    run.passed = !run.result.diverged && m.max_position_error_m <= args.max_position_error_m &&
                 m.max_yaw_error_rad <= args.max_yaw_error_rad;
    std::fprintf(
        stderr, "[%d/%zu] gust %5.2f m/s: %s  position max %.3f m, yaw max %.3f rad%s\n", ++done, runs.size(),
        run.magnitude, run.passed ? "meets   " : "fails   ", m.max_position_error_m, m.max_yaw_error_rad,
        run.result.diverged ? ("  DIVERGED at " + std::to_string(run.result.divergence_time_s) + " s").c_str() : "");
  });
  for (size_t i = 0; i < runs.size(); ++i) {
    if (!errors[i].empty()) throw NumericalError("gust " + FormatDouble(runs[i].magnitude) + " m/s: " + errors[i]);
  }
  return runs;
}

// The largest magnitude up to which every run met the criterion (NaN if none).
double LargestMeetingCriterion(const std::vector<Run>& runs) {
  // The largest magnitude up to which every run met the criterion.
  double largest = std::nan("");
  for (const Run& run : runs) {
    if (!run.passed) break;
    largest = run.magnitude;
  }
  return largest;
}

void WriteSweepJson(const SweepArgs& args, const Scenario& base, const std::string& controller_name,
                    const std::vector<Run>& runs, double largest, std::ostream* json_file) {
  using Json = nlohmann::ordered_json;
  Json out;
  out["scenario"] = base.name;
  out["controller"] = controller_name;
  out["derivatives"] = DerivativeSourceToString(base.derivatives);
  out["criterion"] = {
      {"description",
       "no divergence, max position error and max yaw error within limits over the "
       "metrics window, for this and every smaller magnitude"},
      {"max_position_error_m", args.max_position_error_m},
      {"max_yaw_error_rad", args.max_yaw_error_rad},
      {"metrics_window", {{"start_s", base.simulation.metrics_start_s}, {"end_s", base.simulation.metrics_end_s}}}};
  out["largest_magnitude_meeting_criterion_mps"] = std::isnan(largest) ? Json(nullptr) : Json(largest);
  Json list = Json::array();
  for (const Run& run : runs) {
    Json item = SimulationSummaryJson(run.scenario, controller_name, run.result);
    item["gust_magnitude_mps"] = run.magnitude;
    item["meets_criterion"] = run.passed;
    list.push_back(item);
  }
  out["runs"] = list;
  *json_file << JsonText(out, 2) << "\n";
}

void PrintSweepTable(const SweepArgs& args, const Scenario& base, const std::string& controller_name,
                     const std::vector<Run>& runs, double largest) {
  std::printf("%s, %s, gust %s on %s axes:\n", base.name.c_str(), controller_name.c_str(),
              base.wind.gust.shape == GustOptions::Shape::kStep ? "step" : "1-cos",
              base.wind.gust.axes == GustOptions::Axes::kBody ? "body" : "NED");
  std::printf("  %8s %9s %12s %12s %12s %14s\n", "gust m/s", "criterion", "pos rms m", "pos max m", "yaw max rad",
              "diverged at s");
  for (const Run& run : runs) {
    const TrackingMetrics& m = run.result.metrics;
    char diverged[32] = "-";
    if (run.result.diverged) std::snprintf(diverged, sizeof(diverged), "%.2f", run.result.divergence_time_s);
    std::printf("  %8.2f %9s %12.4f %12.4f %12.4f %14s\n", run.magnitude, run.passed ? "meets" : "fails",
                m.rms_position_error_m, m.max_position_error_m, m.max_yaw_error_rad, diverged);
  }
  if (std::isnan(largest)) {
    std::printf("no magnitude met the criterion (max position error <= %g m, max yaw error <= %g rad)\n",
                args.max_position_error_m, args.max_yaw_error_rad);
  } else {
    std::printf("meets the criterion (max position error <= %g m, max yaw error <= %g rad) up to %g m/s\n",
                args.max_position_error_m, args.max_yaw_error_rad, largest);
  }
}

void RunSweep(const SweepArgs& args) {
  if (!(args.step > 0.0) || !(args.to >= args.from) || !(args.from >= 0.0)) {
    throw InputError("gust-sweep: need 0 <= --from <= --to and --step > 0");
  }
  const Scenario base = LoadScenario(args.scenario, args.overrides);
  if (!base.wind.gust.enabled) {
    throw InputError(args.scenario + ": wind.gust: missing; gust-sweep varies wind.gust.magnitude");
  }
  const Campaign campaign(SweepCampaign(args, base));
  CommandOutputs output_files({args.scenario});
  std::ostream* json_file = output_files.File("--json", args.json);
  const std::string controller_name = MakeScenarioController(base, args.controller)->name();
  const std::vector<Run> runs = FlyRuns(args, campaign);
  const double largest = LargestMeetingCriterion(runs);
  if (json_file) {
    WriteSweepJson(args, base, controller_name, runs, largest, json_file);
    output_files.Commit();
  }
  PrintSweepTable(args, base, controller_name, runs, largest);
}

}  // namespace

void AddGustSweepCommand(CLI::App& app) {
  auto* command = app.add_subcommand("gust-sweep", "Run a scenario over gust magnitudes, on all cores");
  auto args = std::make_shared<SweepArgs>();
  command->add_option("scenario", args->scenario, "scenario file with a wind.gust section")->required();
  command->add_option("--controller", args->controller, "controller (default: the scenario's)");
  command->add_option("--from", args->from, "first gust magnitude [m/s]")->capture_default_str();
  command->add_option("--to", args->to, "last gust magnitude [m/s]")->capture_default_str();
  command->add_option("--step", args->step, "magnitude step [m/s]")->capture_default_str();
  command->add_option("--json", args->json, "write every run's summary and the result (JSON)");
  command->add_option("--set", args->overrides, "override a scenario field: KEY=VALUE, repeatable");
  command->add_option("--jobs", args->jobs, "parallel runs (default: every core; at most 256)")
      ->check(CLI::Range(0, kMaxJobs));
  command->add_option("--max-position-error", args->max_position_error_m, "criterion: max |P - P_ref| [m]")
      ->check(Positive())
      ->capture_default_str();
  command->add_option("--max-yaw-error", args->max_yaw_error_rad, "criterion: max |yaw error| [rad]")
      ->check(Positive())
      ->capture_default_str();
  command->callback([args] { RunSweep(*args); });
}

}  // namespace cli
}  // namespace heli
