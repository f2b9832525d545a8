// heli tune SCENARIO [SCENARIO ...] --controller NAME [--out GAINS.yaml] [--report FILE.json]
//           [--set KEY=VALUE ...] [--evaluations N] [--jobs N] [--margins LIST] [--margins-on NAMES] ...
// Tunes any controller that declares its tunable gains on a set of scenarios under one
// rule (runtime/tuning/controller_tuning.h; docs/tuning.md): the same cost and the same margins
// checked by simulation for every candidate.  Writes the tuned gains (a file to layer on
// the start gains files) and reports, for the start and the tuned gains, every scenario
// and margin case.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/data_directory.h"
#include "runtime/io/json_text.h"
#include "runtime/simulation/flight_log_writer.h"
#include "runtime/tuning/controller_tuning.h"

namespace heli {
namespace cli {
namespace {

struct TuneArgs {
  std::vector<std::string> scenarios;
  std::string controller;
  std::vector<std::string> overrides;
  std::string out, report;
  std::vector<std::string> margins = MarginNames();
  std::vector<std::string> margins_on;  // scenario names; empty: those with an ideal loop
  std::string design_errors_from = DataPath("scenarios/simulation_1_realistic.yaml");
  MarginOptions margin;
  TuningOptions options;
};

std::vector<TuningScenario> TuningScenarios(const TuneArgs& args) {
  std::vector<TuningScenario> list;
  std::vector<std::string> names, unmatched = args.margins_on;
  for (const std::string& path : args.scenarios) {
    const Scenario s = LoadScenario(path, args.overrides);
    TuningScenario t{path, args.overrides, false};
    if (args.margins_on.empty()) {
      t.fly_margins = HasIdealLoop(s);
    } else {
      for (const std::string& name : args.margins_on) t.fly_margins = t.fly_margins || name == s.name;
      unmatched.erase(std::remove(unmatched.begin(), unmatched.end(), s.name), unmatched.end());
    }
    list.push_back(t);
    names.push_back(s.name);
  }
  if (!unmatched.empty()) {
    throw InputError("--margins-on " + JoinNames(unmatched) + ": not among the tuning scenarios (" + JoinNames(names) +
                     ")");
  }
  return list;
}

// "0.1234 / 0.0123" style cells of one case.
void PrintCases(const char* title, const TuningEvaluation& e) {
  std::printf("%s: J = %.6f\n", title, e.cost);
  std::printf("  %-24s %-13s %9s %9s %28s  %s\n", "scenario", "case", "pos rms", "yaw rms",
              "saturated lat/lon/col/ped %", "verdict");
  for (const TuningCaseResult& c : e.cases) {
    const SimulationResult& r = c.run;
    char saturation[64];
    std::snprintf(saturation, sizeof(saturation), "%.1f/%.1f/%.1f/%.1f", 100 * r.saturated_fraction_by_input[0],
                  100 * r.saturated_fraction_by_input[1], 100 * r.saturated_fraction_by_input[2],
                  100 * r.saturated_fraction_by_input[3]);
    std::printf("  %-24s %-13s %8.4fm %7.4frad %28s  %s\n", c.scenario.c_str(),
                c.margin.empty() ? "nominal" : c.margin.c_str(), r.metrics.rms_position_error_m,
                r.metrics.rms_yaw_error_rad, saturation, c.verdict.c_str());
  }
}

nlohmann::ordered_json EvaluationJson(const TuningEvaluation& e, const GainSearchSpace& space,
                                      const std::vector<double>& values) {
  nlohmann::ordered_json j;
  j["cost"] = e.cost;
  nlohmann::ordered_json gains = nlohmann::ordered_json::object();
  for (int i = 0; i < space.size(); ++i) gains[space.gains()[i].name] = values[i];
  j["gains"] = gains;
  j["cases"] = nlohmann::ordered_json::array();
  for (const TuningCaseResult& c : e.cases) {
    const SimulationResult& r = c.run;
    nlohmann::ordered_json k;
    k["scenario"] = c.scenario;
    k["margin"] = c.margin.empty() ? "nominal" : c.margin;
    k["passed"] = c.passed;
    k["verdict"] = c.verdict;
    k["cost"] = c.cost;
    k["diverged"] = r.diverged;
    k["divergence_time_s"] = r.diverged ? nlohmann::ordered_json(r.divergence_time_s) : nlohmann::ordered_json();
    k["rms_position_error_m"] = r.metrics.rms_position_error_m;
    k["max_position_error_m"] = r.metrics.max_position_error_m;
    k["rms_yaw_error_rad"] = r.metrics.rms_yaw_error_rad;
    k["rms_input_rate_per_s"] = r.metrics.rms_input_rate_per_s;
    k["saturated_fraction"] = r.saturated_fraction;
    k["saturated_fraction_by_input"] = r.saturated_fraction_by_input;
    nlohmann::ordered_json frequency = nlohmann::ordered_json::array(), amplitude = frequency, damping = frequency;
    for (const OscillationFigures& f : r.metrics.oscillation) {
      frequency.push_back(f.frequency_hz);
      amplitude.push_back(f.amplitude);
      damping.push_back(f.damping_ratio);
    }
    k["oscillation_frequency_hz"] = frequency;
    k["oscillation_amplitude"] = amplitude;
    k["oscillation_damping_ratio"] = damping;
    k["oscillation_excess"] = r.metrics.oscillation_excess();
    k["oscillating"] = r.metrics.any_oscillation();
    j["cases"].push_back(k);
  }
  return j;
}

std::string CommandLine(const TuneArgs& args) {
  std::string command = "heli tune";
  for (const std::string& s : args.scenarios) command += " " + s;
  command += " --controller " + args.controller;
  for (const std::string& o : args.overrides) command += " --set '" + o + "'";
  const TuningOptions& o = args.options;
  command += " --evaluations " + std::to_string(o.max_evaluations) + " --yaw-weight " +
             FormatDouble(o.yaw_weight_m_per_rad) + " --input-rate-weight " + FormatDouble(o.input_rate_weight_s) +
             " --saturation-weight " + FormatDouble(o.saturation_weight) + " --oscillation-weight " +
             FormatDouble(o.oscillation_weight_m) + " --max-saturated-fraction " +
             FormatDouble(o.max_saturated_fraction) + " --margin-max-saturated-fraction " +
             FormatDouble(o.margin_max_saturated_fraction) + " --gain-range " + FormatDouble(o.gain_range);
  std::string margins;
  for (const std::string& m : args.margins) margins += (margins.empty() ? "" : ",") + m;
  command += " --margins " + margins;
  for (const std::string& m : args.margins_on) command += " --margins-on " + m;
  return command;
}

std::vector<std::string> GainsFileComment(const TuneArgs& args, const TuningProblem& problem, const TuningResult& r) {
  std::vector<std::string> lines = {
      "Gains of " + args.controller + " tuned by heli tune (docs/tuning.md); layer this file on " +
          JoinNames(problem.start_files()) + " (only the tuned keys are here).",
      "Produced by: " + CommandLine(args),
      "J " + FormatNumber(r.start.cost, 6) + " -> " + FormatNumber(r.tuned.cost, 6) + " in " +
          std::to_string(r.evaluations) + " candidates x " + std::to_string(problem.simulations_per_candidate()) +
          " simulations, " + FormatNumber(r.wall_time_s, 3) + " s wall.",
      "Margin cases (a case fails if it diverges or saturates more than " +
          FormatNumber(100 * args.options.margin_max_saturated_fraction) + " % of its samples):"};
  for (const MarginCase& m : MakeMarginCases(args.margins, args.margin, Scenario{})) {
    lines.push_back("  " + m.name + ": " + m.description);
  }
  std::vector<std::string> failed;
  for (const TuningCaseResult& c : r.tuned.cases) {
    if (!c.passed || c.verdict != "ok") failed.push_back(c.scenario + " " + (c.margin.empty() ? "nominal" : c.margin));
  }
  if (!failed.empty()) {
    lines.push_back("NOT MET: " + std::to_string(failed.size()) + " of " + std::to_string(r.tuned.cases.size()) +
                    " cases fail, saturate beyond their limit or limit-cycle (" + JoinNames(failed) + ").");
  }
  lines.push_back("The tuned gains, scenario by scenario and case by case (position / yaw rms,");
  lines.push_back("saturated fraction of lat/lon/col/ped, verdict):");
  for (const TuningCaseResult& c : r.tuned.cases) {
    const SimulationResult& run = c.run;
    lines.push_back("  " + c.scenario + " " + (c.margin.empty() ? "nominal" : c.margin) + ": " +
                    FormatNumber(run.metrics.rms_position_error_m, 3) + " m / " +
                    FormatNumber(run.metrics.rms_yaw_error_rad, 3) + " rad, saturated " +
                    FormatNumber(100 * run.saturated_fraction_by_input[0], 2) + "/" +
                    FormatNumber(100 * run.saturated_fraction_by_input[1], 2) + "/" +
                    FormatNumber(100 * run.saturated_fraction_by_input[2], 2) + "/" +
                    FormatNumber(100 * run.saturated_fraction_by_input[3], 2) + " %, " + c.verdict);
  }
  return lines;
}

void Run(const TuneArgs& args_in) {
  TuneArgs args = args_in;
  CheckTuningOptions(args.options);
  if (!(args.margin.loop_gain > 0.0) || !std::isfinite(args.margin.loop_gain)) {
    throw InputError("--margin-loop-gain must be a finite number > 0, got " + FormatNumber(args.margin.loop_gain));
  }
  if (!(args.margin.delay_s >= 0.0) || !std::isfinite(args.margin.delay_s)) {
    throw InputError("--margin-delay must be a finite number >= 0 [s], got " + FormatNumber(args.margin.delay_s));
  }
  const std::vector<TunableGain>& tunable = FindController(args.controller).tunable_gains;
  if (tunable.empty()) throw InputError("controller '" + args.controller + "' declares no tunable gains");
  if (!args.design_errors_from.empty()) {
    args.margin.design_parameter_scale = LoadScenario(args.design_errors_from).design_parameter_scale;
  }
  const TuningProblem problem(args.controller, tunable, TuningScenarios(args), args.margins, args.margin, args.options);
  // Both outputs are checked before the tuning and written after it, both or neither.
  std::vector<std::string> inputs = args.scenarios;
  for (const std::string& f : problem.start_files()) inputs.push_back(f);
  CommandOutputs output_files(inputs);
  std::ostream* report_file = output_files.File("--report", args.report);
  std::ostream* gains_file = output_files.File("--out", args.out);
  std::fprintf(stderr, "tuning %s: %d gains, %d simulations per candidate, %d candidates at most\n",
               args.controller.c_str(), problem.space().size(), problem.simulations_per_candidate(),
               args.options.max_evaluations);
  const TuningResult r = Tune(problem, args.options, [](int n, double cost, double best) {
    if (n % 10 == 0) std::fprintf(stderr, "  candidate %d: J %.6f (best %.6f)\n", n, cost, best);
  });
  PrintCases("start", r.start);
  PrintCases("tuned", r.tuned);
  std::printf("J %.6f -> %.6f in %d candidates (%d simulations each), %.1f s wall%s\n", r.start.cost, r.tuned.cost,
              r.evaluations, problem.simulations_per_candidate(), r.wall_time_s,
              r.converged ? ", converged" : " (evaluation budget reached)");
  const std::string text = TunedGainsYaml(problem.space(), r.tuned_values, GainsFileComment(args, problem, r));
  if (report_file) {
    nlohmann::ordered_json j;
    j["controller"] = args.controller;
    j["command"] = CommandLine(args);
    j["start_files"] = problem.start_files();
    j["evaluations"] = r.evaluations;
    j["simulations_per_candidate"] = problem.simulations_per_candidate();
    j["converged"] = r.converged;
    j["wall_time_s"] = r.wall_time_s;
    j["start"] = EvaluationJson(r.start, problem.space(), r.start_values);
    j["tuned"] = EvaluationJson(r.tuned, problem.space(), r.tuned_values);
    *report_file << JsonText(j, 2) << "\n";
  }
  if (gains_file) *gains_file << text;
  output_files.Commit();
  if (gains_file) {
    std::printf("wrote %s\n", args.out.c_str());
  } else {
    std::printf("%s", text.c_str());
  }
}

}  // namespace

void AddTuneCommand(CLI::App& app) {
  auto* command =
      app.add_subcommand("tune", "Tune a controller's declared gains on scenarios, margins checked (Nelder-Mead)");
  auto args = std::make_shared<TuneArgs>();
  command->add_option("scenario", args->scenarios, "tuning scenario files (YAML), one or more")->required();
  command->add_option("--controller", args->controller, "controller to tune (pid, backstepping, ...)")->required();
  command->add_option("--set", args->overrides, "override a field of every scenario: KEY=VALUE, repeatable");
  command->add_option("--out", args->out, "write the tuned gains file (YAML, the tuned keys)");
  command->add_option("--report", args->report, "write every case of the start and tuned gains (JSON)");
  TuningOptions& o = args->options;
  command->add_option("--evaluations", o.max_evaluations, "candidates at most")->capture_default_str();
  command->add_option("--jobs", o.jobs, "threads for one candidate's simulations (0: every core)")
      ->capture_default_str();
  command->add_option("--yaw-weight", o.yaw_weight_m_per_rad, "weight of the rms yaw error [m/rad]")
      ->capture_default_str();
  command->add_option("--input-rate-weight", o.input_rate_weight_s, "weight of the rms input rate [s]")
      ->capture_default_str();
  command->add_option("--saturation-weight", o.saturation_weight, "per saturated fraction above the limit")
      ->capture_default_str();
  command
      ->add_option("--oscillation-weight", o.oscillation_weight_m,
                   "per unit of oscillation excess (A / 0.1 - 1)(1 - damping / 0.1), summed over the inputs [m]")
      ->capture_default_str();
  command->add_option("--max-saturated-fraction", o.max_saturated_fraction, "tuning scenarios' saturation limit")
      ->capture_default_str();
  command
      ->add_option("--margin-max-saturated-fraction", o.margin_max_saturated_fraction,
                   "a margin case saturating more fails")
      ->capture_default_str();
  command->add_option("--gain-range", o.gain_range, "log-scale gains stay within [start / range, start x range] (> 1)")
      ->capture_default_str();
  command->add_option("--margins", args->margins, "margin cases (comma-separated): " + JoinNames(MarginNames()))
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--margins-on", args->margins_on,
                      "scenario names to fly the margins on (default: every tuning scenario with an ideal loop)");
  command->add_option("--margin-loop-gain", args->margin.loop_gain, "loop gain of the loop_gain case")
      ->capture_default_str();
  command->add_option("--margin-delay", args->margin.delay_s, "extra input delay of the delay case [s]")
      ->capture_default_str();
  command
      ->add_option("--design-errors-from", args->design_errors_from,
                   "scenario whose controller.design_parameter_scale is the design_model case")
      ->capture_default_str();
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
