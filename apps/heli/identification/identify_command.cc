// heli identify LOG [LOG...] --mapping MAP --params NAME,... [--init FILE] [--hold-out A:B]
// [--out FIT.json] [--params-out FILE.yaml] [--report DIR] [...]: output-error
// identification of model parameters from one or several flight logs, validated on held-out
// data when asked (identification/pipeline/identify.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "apps/heli/identification/cli_support.h"
#include "apps/heli/plots.h"
#include "identification/pipeline/identify.h"
#include "identification/report/fit_report.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"

namespace heli {
namespace cli {
namespace {

// The command line of `heli identify`.  Single values are bound straight to the fields of
// the request (so --help shows the defaults of ident::IdentifyRequest and
// ident::OutputErrorOptions); lists and NAME=VALUE pairs are kept as text and parsed in
// Run(), where their errors name the option.
struct IdentifyArgs {
  ident::IdentifyRequest request;
  ModelSetupArgs setup;
  std::string params, delays, output_bias, segment_input_bias;
  std::vector<std::string> logs, bounds, priors, windows, hold_out, noise, set_values;
  std::string out, params_out, report;
};

// Fills the parts of the request that come as lists and pairs.
void ParseListOptions(const IdentifyArgs& args, ident::IdentifyRequest* request) {
  request->log.log_path = args.logs.front();
  request->log.additional_log_paths.assign(args.logs.begin() + 1, args.logs.end());
  for (const std::string& w : args.windows) request->log.windows.push_back(ParseWindow(w));
  for (const std::string& w : args.hold_out) request->log.hold_out.push_back(ParseWindow(w));
  for (const std::string& v : args.set_values) request->set_values.push_back(ParseNamedValue(v, "--set"));
  ident::OutputErrorOptions& fit = request->fit;
  fit.free_parameters = ParseFreeParameters(args.params, args.bounds, args.priors);
  ApplyModelSetup(args.setup, request->model, &fit);
  if (!args.delays.empty()) fit.delayed_inputs = SplitList(args.delays, "--delays");
  if (!args.output_bias.empty()) fit.output_biases = SplitList(args.output_bias, "--output-bias");
  if (!args.segment_input_bias.empty()) {
    fit.segment_bias_inputs = SplitList(args.segment_input_bias, "--segment-input-bias");
  }
  for (const std::string& n : args.noise) fit.noise_std.push_back(ParseNamedValue(n, "--noise"));
}

void Run(const IdentifyArgs& args) {
  ident::IdentifyRequest request = args.request;
  ParseListOptions(args, &request);
  request.check_options.threads = request.fit.threads;
  // Every output is checked before the fit and written after it, all or none.
  std::vector<std::string> inputs = args.logs;
  inputs.push_back(request.log.mapping_path);
  inputs.push_back(request.init);
  CommandOutputs output_files(inputs);
  std::ostream* params_file = output_files.File("--params-out", args.params_out);
  std::ostream* json_file = output_files.File("--out", args.out);
  const bool report_wanted = output_files.Directory("--report", args.report);

  const ident::IdentifyReport report = ident::RunIdentification(request);
  std::printf("Identification of model %s from %s (mapping %s, start values %s)\n", report.fit.model.c_str(),
              request.log.log_path.c_str(), request.log.mapping_path.c_str(), report.init.path.c_str());
  if (report.check) {
    std::printf("compatibility check: %s\n", report.check->consistent ? "consistent" : "INCONSISTENT");
    for (const std::string& w : report.check->warnings) std::printf("WARNING: check-log: %s\n", w.c_str());
  }
  for (const std::string& n : report.log.flight.notes) std::printf("note (log): %s\n", n.c_str());
  for (const std::string& n : report.notes) std::printf("note: %s\n", n.c_str());
  PrintFit(report.fit);
  if (report.validation) PrintValidation(*report.validation, "held-out data");

  const ident::Json json = ident::FitJson(report);
  if (params_file) *params_file << ident::ParameterFileYaml(report, ident::ParameterSetNameOf(args.params_out));
  if (json_file) *json_file << JsonText(json, 2) << "\n";
  if (report_wanted) {
    ident::WriteReport(args.report, report.fit, json,
                       "Identification of " + report.fit.model + " from " + request.log.log_path);
    DrawFitPlots(args.report);
  }
  output_files.Commit();
}

// Options of the log, the model and its start values, and the files written.
void AddInputOutputOptions(CLI::App& command, IdentifyArgs* args) {
  ident::IdentifyRequest& request = args->request;
  command.add_option("logs", args->logs, "flight logs (.csv, .mat or PX4 ULog .ulg), fitted together")->required();
  command.add_option("--mapping", request.log.mapping_path, "log mapping file (YAML; identification/mappings/)")
      ->required();
  command.add_option("--params", args->params, "parameters to estimate, NAME,NAME,... (others stay fixed)")->required();
  command.add_option("--model", request.model, "model")
      ->check(CLI::IsMember(ident::IdentModelNames()))
      ->capture_default_str();
  command.add_option("--init", request.init, "parameter file with start and fixed values (default: the model's set)");
  command.add_option("--set", args->set_values, "start value NAME=VALUE overriding --init (repeatable)");
  command.add_option("--window", args->windows, "time window BEGIN:END [s] to use (repeatable)");
  command.add_option("--hold-out", args->hold_out,
                     "time window BEGIN:END [s] kept out of the fit and predicted by the fitted model (repeatable)");
  command
      .add_option("--lowpass", request.log.lowpass_hz,
                  "zero-phase low-pass cutoff [Hz] applied to every signal (0: none)")
      ->check(NonNegative());
  command
      .add_option("--sample-rate", request.log.sample_rate_hz, "resampling rate [Hz] (0: from the mapping or the log)")
      ->check(NonNegative());
  AddEnumOption(command, "--remove-trim", &request.remove_trim, "subtract run means (auto: for perturbation models)",
                ident::TrimRemovalToString, ident::StringToTrimRemoval);
  command.add_flag_callback(
      "--no-check", [args] { args->request.check = false; }, "skip the data-compatibility check");
  command.add_option("--out", args->out, "write FIT.json");
  command.add_option("--params-out", args->params_out, "write a parameter file for heli sim --params");
  command.add_option("--report", args->report, "write a report directory (CSV, summary, plots)");
}

// Options of what is simulated and estimated.
void AddModelOptions(CLI::App& command, IdentifyArgs* args) {
  ident::OutputErrorOptions& fit = args->request.fit;
  AddModelSetupOptions(command, &args->setup);
  command.add_option("--delays", args->delays, "inputs whose delay is estimated, NAME,...");
  command.add_option("--delay-init", fit.initial_delay_s, "start value of the delays [s]")->capture_default_str();
  command
      .add_option("--delay-min", fit.delay_lower_s,
                  "lower bound of the delays [s] (negative: the input "
                  "leads the response, a sign of misaligned channels)")
      ->capture_default_str();
  command.add_option("--delay-max", fit.delay_upper_s, "upper bound of the delays [s]")->capture_default_str();
  command.add_option("--output-bias", args->output_bias, "outputs with a measurement bias, NAME,...");
  command.add_option("--segment-input-bias", args->segment_input_bias, "inputs with a free bias per segment");
  command.add_option("--bound", args->bounds, "bounds NAME=LO:HI of an estimated parameter (repeatable)");
  command.add_option("--prior", args->priors, "Gaussian prior NAME=MEAN:STD (repeatable)");
  command.add_option("--noise", args->noise, "fixed noise std NAME=STD of an output (default: estimated)");
}

// Options of the simulation and the solver.
void AddSolverOptions(CLI::App& command, IdentifyArgs* args) {
  ident::OutputErrorOptions& fit = args->request.fit;
  command
      .add_option_function<std::string>(
          "--loss", [&fit](const std::string& text) { ParseLoss(text, &fit.loss, &fit.loss_scale); },
          "robust loss: " + JoinNames(ident::AllNames(ident::LossKindToString)) + " [:scale in noise stds]")
      ->check(LossValidator())
      ->default_str(LossText(fit.loss, fit.loss_scale));
  command.add_option("--segment", fit.segment_s, "multiple-shooting segment length [s]")
      ->check(Positive())
      ->capture_default_str();
  command.add_option("--continuity", fit.continuity_weight, "weight of continuity defects between segments (0: none)")
      ->check(NonNegative())
      ->capture_default_str();
  command.add_option("--substeps", fit.substeps, "RK4 steps per sample interval (at most 100)")
      ->check(InRange(1, 100))
      ->capture_default_str();
  AddInputInterpolationOptions(command, &args->request.input_interpolation);
  AddEnumOption(command, "--derivatives", &fit.derivatives, "sensitivities", ident::DerivativeMethodToString,
                ident::StringToDerivativeMethod);
  command.add_option("--threads", fit.threads, "threads simulating segments")->check(Positive())->capture_default_str();
  command.add_option("--max-iterations", fit.max_iterations, "Levenberg-Marquardt iterations per fit")
      ->check(NonNegative())
      ->capture_default_str();
  command.add_option("--noise-updates", fit.noise_updates, "refits with the residual RMS as noise level (R update)")
      ->check(NonNegative())
      ->capture_default_str();
}

// The tolerances of the fit (identification/time_domain/output_error.h says what each one does).
void AddToleranceOptions(CLI::App& command, IdentifyArgs* args) {
  ident::OutputErrorOptions& fit = args->request.fit;
  const std::string group = "Tolerances of the fit";
  auto add = [&](const std::string& name, auto& field, const std::string& description, const CLI::Validator& check) {
    command.add_option(name, field, description)->check(check)->capture_default_str()->group(group);
  };
  add("--noise-tolerance", fit.noise_update_tolerance,
      "R update: stop when no noise level changes by more than this fraction [1]", NonNegative());
  add("--function-tolerance", fit.function_tolerance, "Ceres: relative cost change at convergence [1]", NonNegative());
  add("--gradient-tolerance", fit.gradient_tolerance, "Ceres: relative projected gradient at convergence [1]",
      NonNegative());
  add("--parameter-tolerance", fit.parameter_tolerance, "Ceres: relative step at convergence [1]", NonNegative());
  add("--min-residuals-per-unknown", fit.min_residuals_per_unknown,
      "refuse data with fewer residuals per unknown (initial states included) [1]", NonNegative());
  add("--min-run-samples", fit.min_run_samples, "runs of valid samples shorter than this are not used [samples]",
      AtLeast(2));
  add("--min-run-fraction", fit.min_run_fraction, "... nor runs shorter than this fraction of a segment [1]",
      NonNegative());
  add("--strict-bound-margin", fit.strict_bound_margin,
      "a strict lower bound (a time constant > 0) moves inside by this fraction of its distance to the start value [1]",
      InRange(0.0, 1.0));
  add("--min-noise-fraction", fit.min_noise_fraction,
      "initial noise level at least this fraction of the output's spread [1]", NonNegative());
  add("--unobserved-defect-scale", fit.unobserved_defect_scale,
      "continuity defects of simulated states that are not outputs are divided by this [SI unit of the state]",
      Positive());
}

// The tolerances and limits of the uncertainty (identification/time_domain/uncertainty.h).
void AddUncertaintyOptions(CLI::App& command, IdentifyArgs* args) {
  ident::UncertaintyOptions& u = args->request.fit.uncertainty;
  const std::string group = "Uncertainty";
  auto add = [&](const std::string& name, auto& field, const std::string& description, const CLI::Validator& check) {
    command.add_option(name, field, description)->check(check)->capture_default_str()->group(group);
  };
  add("--whiteness-alpha", u.whiteness_alpha, "residuals are coloured when the Ljung-Box p-value is below this [1]",
      InRange(0.0, 1.0));
  add("--whiteness-lags", u.whiteness_lags, "Ljung-Box lags, at most", Positive());
  add("--whiteness-max-lag-fraction", u.whiteness_max_lag_fraction, "... and at most this fraction of a segment [1]",
      Positive());
  command
      .add_flag_callback(
          "--no-coloured-correction", [&u] { u.correct_coloured = false; },
          "report the white-noise Cramer-Rao bound even when the residuals are coloured")
      ->group(group);
  add("--correction-band", u.correction_band_std,
      "correction lags: until the autocorrelation is inside this many noise stds / sqrt(samples) [1]", Positive());
  add("--correction-lag-factor", u.correction_lag_factor, "... times this [1]", Positive());
  add("--correction-min-lags", u.correction_min_lags, "... and at least this many lags", NonNegative());
  add("--at-bound-tolerance", u.at_bound_tolerance,
      "an estimate this close to a bound, relative to its magnitude, is at the bound [1]", NonNegative());
  add("--cr-limit", u.cr_percent_limit, "warn about Cramer-Rao bounds above this [% of the estimate]", Positive());
  add("--insensitivity-limit", u.insensitivity_percent_limit, "warn about insensitivities above this [%]", Positive());
  add("--correlation-limit", u.correlation_limit, "warn about |correlations| above this [1]", InRange(0.0, 1.0));
  add("--unidentifiable-std", u.unidentifiable_relative_std,
      "a combination with a larger relative std is unidentifiable [1]", Positive());
  add("--combination-component-min", u.combination_component_min,
      "smallest component of an unidentifiable combination that is listed [1]", InRange(0.0, 1.0));
  add("--dense-covariance-limit", u.dense_covariance_limit_bytes,
      "DENSE_SVD covariance up to this Jacobian size, SPARSE_QR above [bytes]", Positive());
}

}  // namespace

void AddIdentifyCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "identify",
      "Output-error identification (Ceres, multiple shooting) of model parameters from a flight log, "
      "with uncertainties");
  auto args = std::make_shared<IdentifyArgs>();
  AddInputOutputOptions(*command, args.get());
  AddModelOptions(*command, args.get());
  AddSolverOptions(*command, args.get());
  AddToleranceOptions(*command, args.get());
  AddUncertaintyOptions(*command, args.get());
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
