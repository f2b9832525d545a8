#include "identification/pipeline/identify.h"

#include <algorithm>

#include "identification/logs/input_interpolation.h"
#include "identification/time_domain/output_error_setup.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/model/parameter_set.h"

namespace heli {
namespace ident {

std::vector<std::string> SimulationPreset(const IdentModel& model, const std::string& name) {
  const std::string m = model.name();
  std::vector<std::string> states;
  if (name == "full") {
    for (int i = 0; i < model.num_states(); ++i) states.push_back(model.state(i).name);
  } else if (name == "rates_flapping" && (m == "helicopter" || m == "mettler_r50")) {
    states = {"roll_rate", "pitch_rate", "flap_lon", "flap_lat", "flybar_lon", "flybar_lat"};
  } else if (name == "roll" && m == "helicopter") {
    states = {"roll_rate", "flap_lat", "flybar_lat"};
  } else if (name == "pitch" && m == "helicopter") {
    states = {"pitch_rate", "flap_lon", "flybar_lon"};
  } else if (name == "yaw" && m == "helicopter") {
    states = {"yaw_rate", "yaw_gyro_integral"};
  } else if (name == "yaw" && m == "mettler_r50") {
    states = {"yaw_rate", "yaw_rate_feedback"};
  } else if (name == "heave" && m == "helicopter") {
    // The thrust tilts with the flapping, so the flapping states (observable through the
    // rates) come along.
    states = {"v_down", "roll_rate", "pitch_rate", "flap_lon", "flap_lat", "flybar_lon", "flybar_lat"};
  } else if (name == "heave" && m == "mettler_r50") {
    states = {"w_body"};
  } else if (name == "attitude" && m == "kinematics") {
    states = {"roll", "pitch", "yaw"};
  }
  return states;
}

namespace {

// The runs of `runs` split into the samples inside a hold-out window and the others.
void SplitHeldOut(const UniformLog& log, const std::vector<std::pair<int, int>>& runs,
                  const std::vector<TimeWindow>& hold_out, std::vector<std::pair<int, int>>* kept,
                  std::vector<std::pair<int, int>>* held) {
  const auto held_at = [&](int k) {
    for (const TimeWindow& w : hold_out) {
      if (log.time(k) >= w.begin_s && log.time(k) <= w.end_s) return true;
    }
    return false;
  };
  for (const auto& [first, count] : runs) {
    int begin = first;
    for (int k = first; k <= first + count; ++k) {
      const bool boundary = k == first + count || held_at(k) != held_at(begin);
      if (!boundary) continue;
      (held_at(begin) ? held : kept)->push_back({begin, k - begin});
      begin = k;
    }
  }
}

// One log of the request resampled (at `rate_hz`, 0: the mapping's or its own) with its
// selected and held-out runs in its own sample indices.
struct LoadedPart {
  FlightLog flight;
  UniformLog uniform;
  std::vector<std::pair<int, int>> runs, held_out_runs;
};

LoadedPart LoadPart(const std::string& path, const LogMapping& mapping, const LogRequest& request, double rate_hz,
                    std::vector<std::string>* notes) {
  LoadedPart part;
  part.flight = LoadFlightLog(path, mapping);
  ResampleOptions resample;
  resample.sample_rate_hz = rate_hz;
  part.uniform = Resample(part.flight, resample);
  int invalid = 0;
  for (const char v : part.uniform.valid) invalid += !v;
  if (invalid > 0) {
    notes->push_back(path + ": " + std::to_string(invalid) +
                     " resampled points fall into gaps of the time stamps and are not used");
  }
  const std::vector<std::pair<int, int>> selected = SelectRuns(part.uniform, request.windows);
  if (selected.empty()) {
    throw InputError(path + ": no valid samples in the selected time windows (the log spans " +
                     FormatNumber(part.uniform.time(0)) + " to " +
                     FormatNumber(part.uniform.time(part.uniform.size - 1)) + " s)");
  }
  SplitHeldOut(part.uniform, selected, request.hold_out, &part.runs, &part.held_out_runs);
  return part;
}

// Appends `part` to `combined` after one invalid sample, so that no run crosses logs.
void AppendPart(const LoadedPart& part, PreparedLog* combined) {
  UniformLog& log = combined->uniform;
  const auto names_of = [](const UniformLog& l) {
    std::vector<std::string> names = l.names;
    std::sort(names.begin(), names.end());
    return names;
  };
  if (names_of(part.uniform) != names_of(log)) {
    throw InputError(part.flight.path + ": has the signals " + JoinNames(names_of(part.uniform)) + "; the first log " +
                     combined->parts.front().path + " has " + JoinNames(names_of(log)) +
                     ": logs fitted together must supply the same signals");
  }
  // The logs together are held to the bound on one resampled log (uniform_log.h).
  const double bytes = ResampledLogBytes(log.size + 1.0 + part.uniform.size, log.names.size());
  if (!(bytes <= kMaxResampledLogBytes)) {
    throw InputError(part.flight.path + ": the logs resampled at " + FormatNumber(1.0 / log.dt) +
                     " Hz (--sample-rate) " + "would together take " + FormatNumber(bytes / (1 << 20)) +
                     " MiB; at most " + FormatNumber(kMaxResampledLogBytes / (1 << 20)) +
                     " MiB: fewer logs or a lower --sample-rate");
  }
  log.valid.push_back(0);
  for (std::vector<double>& values : log.values) values.push_back(values.back());
  const int offset = log.size + 1;
  for (size_t i = 0; i < log.names.size(); ++i) {
    const std::vector<double>& source = *part.uniform.Find(log.names[i]);
    log.values[i].insert(log.values[i].end(), source.begin(), source.end());
  }
  log.valid.insert(log.valid.end(), part.uniform.valid.begin(), part.uniform.valid.end());
  log.size = offset + part.uniform.size;
  combined->parts.push_back({part.flight.path, offset, part.uniform.size, log.time(offset) - part.uniform.t0});
  for (const auto& [first, count] : part.runs) combined->runs.push_back({first + offset, count});
  for (const auto& [first, count] : part.held_out_runs) combined->held_out_runs.push_back({first + offset, count});
}

// Trims removed from the log (for perturbation models, or as requested) over every run.
UniformLog ModelLog(const IdentModel& model, const PreparedLog& prepared, TrimRemoval remove_trim,
                    std::vector<std::string>* notes) {
  UniformLog log = prepared.uniform;
  const bool remove = remove_trim == TrimRemoval::kAuto ? model.perturbation_model() : remove_trim == TrimRemoval::kOn;
  if (!remove) return log;
  std::vector<std::string> names;
  for (int i = 0; i < model.num_states(); ++i) names.push_back(model.state(i).name);
  for (int j = 0; j < model.num_inputs(); ++j) names.push_back(model.input(j).name);
  RemoveRunMeans(names, prepared.SelectedRuns(), &log);
  notes->push_back(
      "trims removed: the mean of every state and input signal over each selected run is "
      "subtracted (perturbation model)");
  return log;
}

// Resolves how the inputs are interpolated (input_interpolation.h) into `fit`; the choice
// goes to the notes, a contradicted declaration to the warnings.
void ResolveInputInterpolation(const IdentModel& model, const PreparedLog& prepared, InputInterpolation requested,
                               OutputErrorOptions* fit, std::vector<std::string>* notes,
                               std::vector<std::string>* warnings) {
  std::vector<std::string> inputs;
  for (int j = 0; j < model.num_inputs(); ++j) inputs.push_back(model.input(j).name);
  InterpolationChoice choice = ChooseInputInterpolation(prepared.uniform, prepared.runs, inputs, requested,
                                                        prepared.mapping.input_interpolation);
  if (choice.hold && !fit->delayed_inputs.empty()) {
    if (requested == InputInterpolation::kHold) {
      throw InputError("input delays need interpolated inputs; they cannot be estimated with held inputs");
    }
    warnings->push_back(choice.reason + "; but delays are estimated, which needs interpolated inputs: cubic used");
    choice.hold = false;
  }
  fit->hold_inputs = choice.hold;
  notes->push_back(choice.reason);
  warnings->insert(warnings->end(), choice.warnings.begin(), choice.warnings.end());
}

// The prediction of `runs` by the model with `fit`'s set-up and every estimate held fixed:
// one segment per run unless `fit.segment_s` is positive.
OutputErrorResult PredictRuns(const IdentModel& model, const UniformLog& log, OutputErrorOptions fit,
                              const std::vector<std::pair<int, int>>& runs) {
  fit.hold_estimates = true;
  fit.free_parameters.clear();
  fit.output_biases.clear();
  fit.segment_bias_inputs.clear();
  fit.runs = runs;
  if (!(fit.segment_s > 0.0)) {
    int longest = 0;
    for (const auto& run : runs) longest = std::max(longest, run.second);
    fit.segment_s = longest * log.dt;
    fit.min_run_fraction = 0.0;
  }
  return IdentifyOutputError(model, log, fit);
}

}  // namespace

bool PredictionAcceptable(const std::vector<OutputFit>& outputs) {
  for (const OutputFit& o : outputs) {
    if (!(o.theil_u <= kTheilUGuideline)) return false;
  }
  return true;
}

std::vector<std::pair<int, int>> PreparedLog::SelectedRuns() const {
  std::vector<std::pair<int, int>> all = runs;
  all.insert(all.end(), held_out_runs.begin(), held_out_runs.end());
  std::sort(all.begin(), all.end());
  return all;
}

PreparedLog PrepareLog(const LogRequest& request) {
  PreparedLog out;
  out.mapping = LoadLogMapping(request.mapping_path);
  LoadedPart first =
      LoadPart(request.log_path, out.mapping, request,
               request.sample_rate_hz > 0.0 ? request.sample_rate_hz : out.mapping.sample_rate_hz, &out.notes);
  out.parts.push_back({request.log_path, 0, first.uniform.size, 0.0});
  out.uniform = std::move(first.uniform);
  out.runs = first.runs;
  out.held_out_runs = first.held_out_runs;
  out.flight = std::move(first.flight);
  for (const std::string& path : request.additional_log_paths) {
    AppendPart(LoadPart(path, out.mapping, request, 1.0 / out.uniform.dt, &out.notes), &out);
  }
  if (out.parts.size() > 1) {
    out.notes.push_back(std::to_string(out.parts.size()) + " logs fitted together, each resampled at " +
                        FormatNumber(1.0 / out.uniform.dt) + " Hz and placed one after the other");
  }
  if (!request.hold_out.empty()) {
    int held = 0;
    for (const auto& run : out.held_out_runs) held += run.second;
    if (held == 0) throw InputError("--hold-out: the hold-out windows contain no selected sample");
    if (out.runs.empty()) throw InputError("--hold-out: the hold-out windows cover every selected sample");
    out.notes.push_back(FormatNumber(held * out.uniform.dt) + " s held out of the fit for validation");
  }
  if (request.lowpass_hz > 0.0) {
    const std::vector<std::pair<int, int>> runs = out.SelectedRuns();
    // A cutoff below one cycle over the longest run leaves only the runs' means: the fit
    // would report "no excitation" for what the filter removed.
    int longest = 0;
    for (const auto& run : runs) longest = std::max(longest, run.second);
    const double lowest_hz = 1.0 / (longest * out.uniform.dt);
    if (request.lowpass_hz < lowest_hz) {
      throw InputError("--lowpass " + FormatNumber(request.lowpass_hz) + " Hz: below " + FormatNumber(lowest_hz) +
                       " Hz, one cycle over the longest selected run (" + FormatNumber(longest * out.uniform.dt) +
                       " s): the filter would remove every variation the fit needs");
    }
    for (std::vector<double>& values : out.uniform.values) {
      ZeroPhaseLowPass(out.uniform.dt, request.lowpass_hz, &values, runs);
    }
    out.notes.push_back("every signal low-pass filtered at " + FormatNumber(request.lowpass_hz) +
                        " Hz (zero phase, forward and backward second-order Butterworth)");
  }
  return out;
}

void SetStartValues(const IdentModel& model, const std::vector<std::pair<std::string, double>>& set_values,
                    ModelParameters* init) {
  for (const auto& [name, value] : set_values) {
    const int i = model.FindParameter(name);
    if (i < 0) throw InputError("--set: '" + name + "' is not a parameter of model " + model.name());
    CheckParameterRange(model.parameter(i), value, "--set", name);
    init->values[i] = value;
    init->sources[i] = "start value set on the command line (--set " + name + "=" + FormatNumber(value, 10) + ")";
  }
}

IdentifyReport RunIdentification(const IdentifyRequest& request) {
  IdentifyReport report;
  report.request = request;
  const std::unique_ptr<IdentModel> model = MakeIdentModel(request.model);
  report.init = LoadIdentModelParameters(*model, request.init.empty() ? model->default_parameter_set() : request.init);
  for (int i = 0; i < model->num_parameters(); ++i) report.parameter_units.push_back(model->parameter(i).unit);
  SetStartValues(*model, request.set_values, &report.init);
  report.log = PrepareLog(request.log);
  report.notes = report.log.notes;

  const UniformLog log = ModelLog(*model, report.log, request.remove_trim, &report.notes);
  std::vector<std::string> warnings;
  ResolveInputInterpolation(*model, report.log, request.input_interpolation, &report.request.fit, &report.notes,
                            &warnings);
  OutputErrorOptions fit = report.request.fit;
  fit.initial_parameters = report.init.values;
  fit.runs = report.log.runs;
  {
    // The fit's set-up refuses a bad option (InputError naming it) before the
    // compatibility check's minutes on a long log, not after them; the fit sets up again.
    internal::FitData scratch;
    OutputErrorResult scratch_result;
    internal::SetUpOutputError(*model, log, fit, &scratch, &scratch_result);
  }
  if (request.check) {
    const bool checkable = report.log.uniform.Find("roll") && report.log.uniform.Find("pitch") &&
                           report.log.uniform.Find("roll_rate") && report.log.uniform.Find("pitch_rate") &&
                           report.log.uniform.Find("yaw_rate");
    if (checkable) {
      report.check = CheckCompatibility(report.log.uniform, report.log.runs, request.check_options);
    } else {
      report.notes.push_back("compatibility check skipped: the log lacks roll, pitch and the body rates");
    }
  }

  report.fit = IdentifyOutputError(*model, log, fit);
  report.fit.warnings.insert(report.fit.warnings.begin(), warnings.begin(), warnings.end());
  if (!report.log.held_out_runs.empty()) {
    OutputErrorOptions held = report.request.fit;
    held.initial_parameters = report.fit.parameters;
    held.simulated_states = report.fit.simulated_states;
    held.segment_s = 0.0;
    for (const Estimate& e : report.fit.estimates) {
      if (e.kind == EstimateKind::kDelay) held.initial_delays_s.push_back({e.name, e.estimate});
    }
    if (!request.fit.output_biases.empty()) {
      report.notes.push_back("validation on the held-out data without the fitted output biases");
    }
    report.validation = PredictRuns(*model, log, held, report.log.held_out_runs);
  }
  return report;
}

ValidationReport RunValidation(const ValidateRequest& request) {
  ValidationReport report;
  report.request = request;
  const std::unique_ptr<IdentModel> model = MakeIdentModel(request.model);
  report.parameters = LoadIdentModelParameters(
      *model, request.parameters.empty() ? model->default_parameter_set() : request.parameters);
  report.log = PrepareLog(request.log);
  report.notes = report.log.notes;
  const UniformLog log = ModelLog(*model, report.log, request.remove_trim, &report.notes);
  OutputErrorOptions fit = request.fit;
  fit.segment_s = request.segment_s;
  fit.initial_parameters = report.parameters.values;
  // The fit's delays, held fixed: the bounds only need to contain them (and the 0 s default).
  fit.delay_lower_s = std::min(fit.delay_lower_s, 0.0);
  for (const auto& [input, delay] : request.delays_s) {
    fit.delayed_inputs.push_back(input);
    fit.initial_delays_s.push_back({input, delay});
    fit.delay_lower_s = std::min(fit.delay_lower_s, delay);
    fit.delay_upper_s = std::max(fit.delay_upper_s, delay);
  }
  std::vector<std::string> warnings;
  ResolveInputInterpolation(*model, report.log, request.input_interpolation, &fit, &report.notes, &warnings);
  report.request.fit.hold_inputs = fit.hold_inputs;
  report.result = PredictRuns(*model, log, fit, report.log.SelectedRuns());
  report.result.warnings.insert(report.result.warnings.begin(), warnings.begin(), warnings.end());
  return report;
}

}  // namespace ident
}  // namespace heli
