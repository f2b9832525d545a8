// heli identify LOG --mapping MAP --params NAME,... [--init FILE] [--out FIT.json]
// [--params-out FILE.yaml] [--report DIR] [...]: output-error identification of model
// parameters from a flight log (identification/identify.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/identification/cli_support.h"
#include "apps/heli/commands.h"
#include "apps/heli/plots.h"
#include "runtime/atomic_file.h"
#include "runtime/errors.h"
#include "identification/fit_report.h"
#include "identification/identify.h"

namespace heli {
namespace cli {
namespace {

struct IdentifyArgs {
  std::string log, mapping, params, model = "helicopter", init;
  std::string simulate, outputs, assume, delays, output_bias, segment_input_bias;
  std::vector<std::string> bounds, priors, windows, noise, initial_states, set_values;
  std::string loss = "none", derivatives = "analytic", remove_trim = "auto";
  double delay_init_s = 0.0, delay_min_s = 0.0, delay_max_s = 0.2, segment_s = 2.0, continuity = 0.0;
  double lowpass_hz = 0.0, sample_rate_hz = 0.0;
  int substeps = 1, threads = 1, max_iterations = 100;
  bool hold_inputs = false, no_check = false;
  std::string out, params_out, report;
};

ident::FreeParameter* FindFree(std::vector<ident::FreeParameter>* free, const std::string& name,
                               const std::string& option) {
  for (ident::FreeParameter& p : *free) {
    if (p.name == name) return &p;
  }
  throw InputError(option + ": '" + name + "' is not among the estimated parameters (--params)");
}

void Run(const IdentifyArgs& args) {
  ident::IdentifyRequest request;
  request.log.log_path = args.log;
  request.log.mapping_path = args.mapping;
  request.log.sample_rate_hz = args.sample_rate_hz;
  request.log.lowpass_hz = args.lowpass_hz;
  for (const std::string& w : args.windows) request.log.windows.push_back(ident::ParseWindow(w));
  request.model = args.model;
  request.init = args.init;
  for (const std::string& v : args.set_values) request.set_values.push_back(ParseNamedValue(v, "--set"));
  request.check = !args.no_check;
  if (args.remove_trim == "on") {
    request.remove_trim = true;
  } else if (args.remove_trim == "off") {
    request.remove_trim = false;
  } else if (args.remove_trim != "auto") {
    throw InputError("--remove-trim " + args.remove_trim + ": expected auto, on or off");
  }

  ident::OutputErrorOptions& fit = request.fit;
  for (const std::string& name : SplitList(args.params, "--params")) {
    ident::FreeParameter p;
    p.name = name;
    fit.free_parameters.push_back(p);
  }
  for (const std::string& b : args.bounds) {
    std::string name;
    double lo = 0.0, hi = 0.0;
    ParseNamedPair(b, "--bound", &name, &lo, &hi);
    ident::FreeParameter* p = FindFree(&fit.free_parameters, name, "--bound");
    p->lower = lo;
    p->upper = hi;
  }
  for (const std::string& text : args.priors) {
    std::string name;
    double mean = 0.0, std = 0.0;
    ParseNamedPair(text, "--prior", &name, &mean, &std);
    FindFree(&fit.free_parameters, name, "--prior")->prior = ident::Prior{mean, std};
  }
  const std::unique_ptr<ident::IdentModel> model = ident::MakeIdentModel(args.model);
  if (!args.simulate.empty()) {
    fit.simulated_states = ident::SimulationPreset(*model, args.simulate);
    if (fit.simulated_states.empty()) fit.simulated_states = SplitList(args.simulate, "--simulate");
  }
  if (!args.outputs.empty()) fit.outputs = SplitList(args.outputs, "--outputs");
  if (!args.assume.empty()) {
    for (const std::string& a : SplitList(args.assume, "--assume")) fit.assumed_states.push_back(ParseNamedValue(a, "--assume"));
  }
  for (const std::string& s : args.initial_states) fit.initial_states.push_back(ParseNamedValue(s, "--initial-state"));
  if (!args.delays.empty()) fit.delayed_inputs = SplitList(args.delays, "--delays");
  fit.initial_delay_s = args.delay_init_s;
  fit.delay_lower_s = args.delay_min_s;
  fit.delay_upper_s = args.delay_max_s;
  if (!args.output_bias.empty()) fit.output_biases = SplitList(args.output_bias, "--output-bias");
  if (!args.segment_input_bias.empty()) {
    fit.segment_bias_inputs = SplitList(args.segment_input_bias, "--segment-input-bias");
  }
  for (const std::string& n : args.noise) fit.noise_std.push_back(ParseNamedValue(n, "--noise"));
  fit.segment_s = args.segment_s;
  fit.substeps = args.substeps;
  fit.hold_inputs = args.hold_inputs;
  ident::ParseLoss(args.loss, &fit.loss, &fit.loss_scale);
  fit.continuity_weight = args.continuity;
  if (args.derivatives == "analytic") {
    fit.derivatives = ident::DerivativeMethod::kAnalytic;
  } else if (args.derivatives == "autodiff") {
    fit.derivatives = ident::DerivativeMethod::kAutodiff;
  } else {
    throw InputError("--derivatives " + args.derivatives + ": expected analytic or autodiff");
  }
  fit.threads = args.threads;
  fit.max_iterations = args.max_iterations;
  request.check_options.threads = args.threads;

  const ident::IdentifyReport report = ident::RunIdentification(request);
  std::printf("Identification of model %s from %s (mapping %s, start values %s)\n", report.fit.model.c_str(),
              args.log.c_str(), args.mapping.c_str(), report.init.path.c_str());
  if (report.check) {
    std::printf("compatibility check: %s\n", report.check->consistent ? "consistent" : "INCONSISTENT");
    for (const std::string& w : report.check->warnings) std::printf("WARNING: check-log: %s\n", w.c_str());
  }
  for (const std::string& n : report.notes) std::printf("note: %s\n", n.c_str());
  PrintFit(report.fit);

  // Everything is computed before anything is written; each file is complete or absent.
  const ident::Json json = ident::FitJson(report);
  if (!args.params_out.empty()) {
    std::string name = args.params_out.substr(args.params_out.find_last_of('/') + 1);
    if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml") name.resize(name.size() - 5);
    WriteFileAtomically(args.params_out, ident::ParameterFileYaml(report, name));
  }
  if (!args.out.empty()) WriteFileAtomically(args.out, json.dump(2) + "\n");
  if (!args.report.empty()) {
    ident::WriteReport(args.report, report.fit, json, "Identification of " + report.fit.model + " from " + args.log);
    DrawFitPlots(args.report);
  }
}

}  // namespace

void AddIdentifyCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "identify", "Output-error identification (Ceres, multiple shooting) of model parameters from a flight log, "
                  "with uncertainties");
  auto args = std::make_shared<IdentifyArgs>();
  command->add_option("log", args->log, "flight log (.csv or .mat)")->required();
  command->add_option("--mapping", args->mapping, "log mapping file (YAML; identification/mappings/)")->required();
  command->add_option("--params", args->params, "parameters to estimate, NAME,NAME,... (others stay fixed)")->required();
  command->add_option("--model", args->model, "model: helicopter, mettler_r50, kinematics")->capture_default_str();
  command->add_option("--init", args->init, "parameter file with start and fixed values (default: the model's set)");
  command->add_option("--set", args->set_values, "start value NAME=VALUE overriding --init (repeatable)");
  command->add_option("--simulate", args->simulate,
                      "simulated states: a preset (rates_flapping, roll, pitch, yaw, heave, full) or NAME,...; "
                      "other states come from the log (default: every state that affects an output)");
  command->add_option("--outputs", args->outputs, "fitted outputs NAME,... (default: simulated states in the log)");
  command->add_option("--assume", args->assume, "hold states at constants instead of the log: NAME=VALUE,...");
  command->add_option("--initial-state", args->initial_states, "start guess NAME=VALUE of an unlogged simulated state");
  command->add_option("--delays", args->delays, "inputs whose delay is estimated, NAME,...");
  command->add_option("--delay-init", args->delay_init_s, "start value of the delays [s]")->capture_default_str();
  command->add_option("--delay-min", args->delay_min_s, "lower bound of the delays [s] (negative: the input "
                      "leads the response, a sign of misaligned channels)")->capture_default_str();
  command->add_option("--delay-max", args->delay_max_s, "upper bound of the delays [s]")->capture_default_str();
  command->add_option("--output-bias", args->output_bias, "outputs with a measurement bias, NAME,...");
  command->add_option("--segment-input-bias", args->segment_input_bias, "inputs with a free bias per segment");
  command->add_option("--bound", args->bounds, "bounds NAME=LO:HI of an estimated parameter (repeatable)");
  command->add_option("--prior", args->priors, "Gaussian prior NAME=MEAN:STD (repeatable)");
  command->add_option("--noise", args->noise, "fixed noise std NAME=STD of an output (default: estimated)");
  command->add_option("--loss", args->loss, "robust loss: none, huber, cauchy, soft_l1 [:scale in stds]")
      ->capture_default_str();
  command->add_option("--segment", args->segment_s, "multiple-shooting segment length [s]")->capture_default_str();
  command->add_option("--continuity", args->continuity, "weight of continuity defects between segments (0: none)")
      ->capture_default_str();
  command->add_option("--window", args->windows, "time window BEGIN:END [s] to use (repeatable)");
  command->add_option("--lowpass", args->lowpass_hz, "zero-phase low-pass cutoff [Hz] applied to every signal");
  command->add_option("--sample-rate", args->sample_rate_hz, "resampling rate [Hz] (default: from the log)");
  command->add_option("--substeps", args->substeps, "RK4 steps per sample interval")->capture_default_str();
  command->add_flag("--hold-inputs", args->hold_inputs, "zero-order-hold inputs (as a simulator holds them)");
  command->add_option("--remove-trim", args->remove_trim, "subtract run means: auto (perturbation models), on, off")
      ->capture_default_str();
  command->add_option("--derivatives", args->derivatives, "sensitivities: analytic or autodiff")->capture_default_str();
  command->add_flag("--no-check", args->no_check, "skip the data-compatibility check");
  command->add_option("--threads", args->threads, "threads simulating segments")->capture_default_str();
  command->add_option("--max-iterations", args->max_iterations, "Levenberg-Marquardt iterations per fit")
      ->capture_default_str();
  command->add_option("--out", args->out, "write FIT.json");
  command->add_option("--params-out", args->params_out, "write a parameter file for heli sim --params");
  command->add_option("--report", args->report, "write a report directory (CSV, summary, plots)");
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
