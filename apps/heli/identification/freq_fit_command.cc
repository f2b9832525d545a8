// heli freq-fit FR.json --model M --params NAME,... [--pairs IN/OUT,...] [--delays IN,...]
// [--json FIT.json] [--params-out FILE.yaml] [...]: frequency-domain (CIFER-style) fit of
// model parameters and input delays to the frequency responses that `heli freq-response`
// wrote (identification/frequency_domain/frequency_domain_fit.h).  A separate command rather than an
// `identify --domain` switch: it reads a response file, not a log and a mapping, and none
// of identify's simulation, segment and noise options apply.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "apps/heli/identification/cli_support.h"
#include "identification/pipeline/frequency_pipeline.h"
#include "identification/report/fit_report.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"

namespace heli {
namespace cli {
namespace {

struct FreqFitArgs {
  std::string responses, model = "helicopter", init;
  std::string params, pairs, delays, trim_velocity;
  std::vector<std::string> bounds, priors, ranges, set_values;
  ident::FrequencyFitOptions options;
  std::string json, params_out;
};

// "delta_lat/roll_rate" -> (input, output).
std::pair<std::string, std::string> ParsePairName(const std::string& text, const std::string& option) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) {
    throw InputError(option + " " + text + ": expected INPUT/OUTPUT (for example delta_lat/roll_rate)");
  }
  return {text.substr(0, slash), text.substr(slash + 1)};
}

// The pairs (--pairs) with their ranges (--range IN/OUT=LO:HI, rad/s).
std::vector<ident::PairRange> ParsePairs(const FreqFitArgs& args) {
  std::vector<ident::PairRange> pairs;
  if (!args.pairs.empty()) {
    for (const std::string& item : SplitList(args.pairs, "--pairs")) {
      const auto [input, output] = ParsePairName(item, "--pairs");
      pairs.push_back(ident::PairRange{input, output});
    }
  }
  for (const std::string& text : args.ranges) {
    std::string name;
    double lo = 0.0, hi = 0.0;
    ParseNamedPair(text, "--range", &name, &lo, &hi);
    const auto [input, output] = ParsePairName(name, "--range");
    ident::PairRange* target = nullptr;
    for (ident::PairRange& p : pairs) {
      if (p.input == input && p.output == output) target = &p;
    }
    if (target == nullptr) throw InputError("--range " + text + ": the pair is not among --pairs");
    if (!(lo >= 0.0 && lo < hi)) throw InputError("--range " + text + ": expected 0 <= LO < HI [rad/s]");
    target->min_rad_s = lo;
    target->max_rad_s = hi;
  }
  return pairs;
}

void PrintResult(const ident::FrequencyFitResult& fit) {
  std::printf("%-22s %14s %12s %9s %9s %s\n", "unknown", "estimate", "CR (std)", "CR %", "I %", "unit");
  for (const ident::Estimate& e : fit.estimates) {
    std::printf("%-22s %14.6g %12.4g %9s %9s %s%s\n", ident::EstimateLabel(e).c_str(), e.estimate, e.std,
                std::isfinite(e.cr_percent) ? FormatNumber(e.cr_percent, 3).c_str() : "-",
                std::isfinite(e.insensitivity_percent) ? FormatNumber(e.insensitivity_percent, 3).c_str() : "-",
                e.unit.c_str(), e.at_bound ? " (at bound)" : "");
  }
  std::printf("\n%-32s %8s %8s %18s\n", "pair", "J", "points", "range [rad/s]");
  for (const ident::FittedPair& p : fit.pairs) {
    std::printf("%-32s %8.3f %8zu %8.3g - %-8.3g\n", (p.input + " -> " + p.output).c_str(), p.cost,
                p.points.frequency_rad_s.size(), p.points.frequency_rad_s.front(), p.points.frequency_rad_s.back());
  }
  std::printf("J_avg %.3f (guideline <= 100); %d iterations, %s\n", fit.average_cost, fit.solver.iterations,
              ceres::TerminationTypeToString(fit.solver.termination));
  for (const std::string& n : fit.notes) std::printf("note: %s\n", n.c_str());
  for (const std::string& w : fit.warnings) std::printf("WARNING: %s\n", w.c_str());
}

void Run(const FreqFitArgs& args) {
  ident::FrequencyFitRequest request;
  request.responses_path = args.responses;
  request.model = args.model;
  request.init = args.init;
  for (const std::string& text : args.set_values) request.set_values.push_back(ParseNamedValue(text, "--set"));
  request.options = args.options;
  request.options.free_parameters = ParseFreeParameters(args.params, args.bounds, args.priors);
  request.options.pairs = ParsePairs(args);
  if (!args.delays.empty()) request.options.delayed_inputs = SplitList(args.delays, "--delays");
  if (!args.trim_velocity.empty()) {
    const std::vector<std::string> v = SplitList(args.trim_velocity, "--trim-velocity");
    if (v.size() != 3) throw InputError("--trim-velocity " + args.trim_velocity + ": expected VN,VE,VD [m/s]");
    ident::TrimRequest& trim = request.options.trim;
    double* targets[] = {&trim.v_north_mps, &trim.v_east_mps, &trim.v_down_mps};
    for (int k = 0; k < 3; ++k) *targets[k] = ParseNamedValue("v=" + v[k], "--trim-velocity").second;
  }
  // Every output is checked before the fit and written after it, all or none.
  CommandOutputs output_files({args.responses, args.init});
  std::ostream* params_file = output_files.File("--params-out", args.params_out);
  std::ostream* json_file = output_files.File("--json", args.json);
  const ident::FrequencyFitRun run = ident::RunFrequencyFit(request);
  std::printf("Frequency-domain fit of model %s to %s (start values %s)\n", run.result.model.c_str(),
              args.responses.c_str(), run.init.path.c_str());
  PrintResult(run.result);
  if (params_file)
    *params_file << ident::FrequencyFitParameterFileYaml(run, ident::ParameterSetNameOf(args.params_out));
  if (json_file) *json_file << JsonText(ident::FrequencyFitJson(run), 2) << "\n";
  output_files.Commit();
}

void AddOptions(CLI::App& command, FreqFitArgs* args) {
  ident::FrequencyFitOptions& o = args->options;
  command.add_option("responses", args->responses, "frequency responses (JSON of heli freq-response --json)")
      ->required();
  command.add_option("--model", args->model, "model")
      ->check(CLI::IsMember(ident::IdentModelNames()))
      ->capture_default_str();
  command.add_option("--params", args->params, "parameters to estimate, NAME,NAME,... (others stay fixed)")->required();
  command.add_option("--init", args->init, "parameter file with start and fixed values (default: the model's set)");
  command.add_option("--set", args->set_values, "start value NAME=VALUE overriding --init (repeatable)");
  command.add_option("--pairs", args->pairs, "fitted pairs INPUT/OUTPUT,... (default: every pair of the file)");
  command.add_option("--range", args->ranges, "frequency range INPUT/OUTPUT=LO:HI [rad/s] of a pair (repeatable)");
  command.add_option("--delays", args->delays, "inputs whose pure delay is estimated, NAME,...");
  command.add_option("--delay-init", o.initial_delay_s, "start value of the delays [s]")->capture_default_str();
  command.add_option("--delay-min", o.delay_lower_s, "lower bound of the delays [s]")->capture_default_str();
  command.add_option("--delay-max", o.delay_upper_s, "upper bound of the delays [s]")->capture_default_str();
  command.add_option("--bound", args->bounds, "bounds NAME=LO:HI of an estimated parameter (repeatable)");
  command.add_option("--prior", args->priors, "Gaussian prior NAME=MEAN:STD (repeatable)");
  command.add_option("--trim-velocity", args->trim_velocity,
                     "helicopter: NED velocity VN,VE,VD [m/s] of the trim it is linearised about (default hover)");
  command.add_option("--json,--out", args->json, "write FIT.json");
  command.add_option("--params-out", args->params_out, "write a parameter file for heli sim --params");
}

void AddCostOptions(CLI::App& command, FreqFitArgs* args) {
  ident::FrequencyFitOptions& o = args->options;
  const std::string group = "Cost, solver and guidelines";
  auto add = [&](const std::string& name, auto& field, const std::string& description, const CLI::Validator& check) {
    command.add_option(name, field, description)->check(check)->capture_default_str()->group(group);
  };
  add("--min-coherence", o.min_coherence, "points with a lower coherence gamma^2 are not fitted [1]", InRange(0, 1));
  add("--points-per-decade", o.points_per_decade, "fitted frequencies per decade (n_w) [1]", Positive());
  add("--magnitude-weight", o.magnitude_weight, "W_g [1/dB^2]", NonNegative());
  add("--phase-weight", o.phase_weight, "W_p [1/deg^2]", NonNegative());
  add("--min-points", o.min_points, "a pair with fewer coherent points is refused", AtLeast(1));
  AddEnumOption(command, "--derivatives", &o.derivatives, "sensitivities", ident::FrequencyDerivativesToString,
                ident::StringToFrequencyDerivatives)
      ->group(group);
  add("--difference-step", o.difference_step, "relative step of central differences [1]", Positive());
  add("--max-iterations", o.max_iterations, "Levenberg-Marquardt iterations", NonNegative());
  add("--function-tolerance", o.function_tolerance, "Ceres: relative cost change at convergence [1]", NonNegative());
  add("--gradient-tolerance", o.gradient_tolerance, "Ceres: relative projected gradient [1]", NonNegative());
  add("--parameter-tolerance", o.parameter_tolerance, "Ceres: relative step at convergence [1]", NonNegative());
  add("--average-cost-limit", o.average_cost_limit, "warn when J_avg exceeds this [1]", Positive());
  add("--pair-cost-limit", o.pair_cost_limit, "warn when a pair's J exceeds this [1]", Positive());
  add("--cr-limit", o.uncertainty.cr_percent_limit, "CR% above this: not determined [%]", Positive());
  add("--insensitivity-limit", o.uncertainty.insensitivity_percent_limit, "I% above this: not determined [%]",
      Positive());
  add("--correlation-limit", o.uncertainty.correlation_limit, "|correlation| at or above this: not determined [1]",
      InRange(0, 1));
}

}  // namespace

void AddFreqFitCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "freq-fit",
      "Frequency-domain (CIFER-style) fit of model parameters and input delays to measured frequency responses, "
      "with Cramer-Rao bounds and insensitivities");
  auto args = std::make_shared<FreqFitArgs>();
  AddOptions(*command, args.get());
  AddCostOptions(*command, args.get());
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
