// Flight logs and identification (identification/): logs through a mapping as columns,
// log-info of a ULog, and check-log, identify, validate, freq-response and freq-fit through
// the pipelines the command line runs (identification/pipeline/), each returning the JSON the
// command writes and its numbers as arrays.  A command's options are keywords named as its
// long options (--max-time-shift: max_time_shift), checked as the command line checks them;
// its output files (json, out, params_out) are written as the command writes them, all or
// none, never over one of its inputs.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "identification/compatibility/compatibility_check.h"
#include "identification/logs/flight_log_reader.h"
#include "identification/logs/signals.h"
#include "identification/logs/ulog_file.h"
#include "identification/logs/uniform_log.h"
#include "identification/pipeline/frequency_pipeline.h"
#include "identification/pipeline/identify.h"
#include "identification/report/fit_report.h"
#include "identification/report/frequency_fit_report.h"
#include "identification/report/ulog_summary.h"
#include "python/bindings/bindings.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/input_file.h"
#include "runtime/io/json_text.h"

namespace heli {
namespace python {
namespace {

using NC = NumberCheck;

std::string SignalUnit(const std::string& name) {
  const ident::SignalInfo* info = ident::FindSignal(name);
  return info != nullptr ? info->unit : "";
}

py::tuple ReadLog(const std::string& log_path, const std::string& mapping_path, bool resample, double sample_rate) {
  ident::FlightLog log;
  ident::UniformLog uniform;
  {
    py::gil_scoped_release release;
    const ident::LogMapping mapping = ident::LoadLogMapping(mapping_path);
    log = ident::LoadFlightLog(log_path, mapping);
    if (resample) {
      ident::ResampleOptions options;
      options.sample_rate_hz = sample_rate > 0.0 ? sample_rate : mapping.sample_rate_hz;
      uniform = ident::Resample(log, options);
    }
  }
  std::vector<LogChannel> columns = {{"time", "s"}};
  std::vector<double> rows;
  py::dict meta;
  meta["path"] = log.path;
  meta["mapping"] = log.mapping_path;
  meta["notes"] = log.notes;
  if (!resample) {
    for (const ident::LogSignal& s : log.signals) columns.push_back({s.name, SignalUnit(s.name)});
    for (std::size_t k = 0; k < log.time.size(); ++k) {
      rows.push_back(log.time[k]);
      for (const ident::LogSignal& s : log.signals) rows.push_back(s.values[k]);
    }
    py::dict sources;
    for (const ident::LogSignal& s : log.signals) sources[py::str(s.name)] = s.source;
    meta["sources"] = sources;
  } else {
    for (const std::string& name : uniform.names) columns.push_back({name, SignalUnit(name)});
    columns.push_back({"valid", "1"});
    for (int k = 0; k < uniform.size; ++k) {
      rows.push_back(uniform.time(k));
      for (const std::vector<double>& v : uniform.values) rows.push_back(v[k]);
      rows.push_back(uniform.valid[k] ? 1.0 : 0.0);
    }
    meta["sample_rate_hz"] = 1.0 / uniform.dt;
  }
  return py::make_tuple(ColumnTable(columns, rows), meta);
}

py::object LogInfo(const std::string& path) {
  nlohmann::ordered_json json;
  {
    py::gil_scoped_release release;
    json = ident::UlogSummaryJson(ident::ReadUlogFile(path));
  }
  return JsonToPython(json);
}

// --- keywords shared by the commands -------------------------------------------------------

template <typename Enum>
void TakeEnum(Keywords& k, const char* name, Enum* value, const char* (*to_string)(Enum),
              bool (*from_string)(const std::string&, Enum*)) {
  std::string text;
  if (!k.Take(name, &text)) return;
  if (!from_string(text, value)) {
    throw InputError(OptionName(name) + ": '" + text + "' is not one of " + JoinNames(ident::AllNames(to_string)));
  }
}

// window=[(begin, end), ...] [s].
std::vector<ident::TimeWindow> TakeWindows(Keywords& k, const char* name) {
  std::vector<ident::TimeWindow> windows;
  const py::object list = k.TakeObject(name);
  if (list.is_none()) return windows;
  for (const py::handle item : list) {
    const auto [begin, end] = item.cast<std::pair<double, double>>();
    if (!(begin < end)) {
      throw InputError(OptionName(name) + " " + FormatNumber(begin, 6) + ":" + FormatNumber(end, 6) +
                       ": expected BEGIN:END in seconds with BEGIN < END");
    }
    windows.push_back({begin, end});
  }
  return windows;
}

// The log, its windows, resampling and filter: sample_rate, window, lowpass (and hold_out).
ident::LogRequest TakeLogRequest(Keywords& k, const std::vector<std::string>& logs, const std::string& mapping) {
  if (logs.empty()) throw InputError("logs: give at least one flight log");
  ident::LogRequest request;
  request.log_path = logs.front();
  request.additional_log_paths.assign(logs.begin() + 1, logs.end());
  request.mapping_path = mapping;
  k.Take("sample_rate", &request.sample_rate_hz, NC::NonNegative());
  k.Take("lowpass", &request.lowpass_hz, NC::NonNegative());
  request.windows = TakeWindows(k, "window");
  return request;
}

// params=[NAME, ...], bound={NAME: (lo, hi)}, prior={NAME: (mean, std)}.
std::vector<ident::FreeParameter> TakeFreeParameters(Keywords& k, const std::vector<std::string>& params) {
  std::vector<ident::FreeParameter> free;
  for (const std::string& name : params) free.push_back(ident::FreeParameter{name, {}, {}, {}});
  auto find = [&](const std::string& name, const char* option) -> ident::FreeParameter& {
    for (ident::FreeParameter& p : free) {
      if (p.name == name) return p;
    }
    throw InputError(OptionName(option) + ": '" + name + "' is not among the estimated parameters (--params)");
  };
  for (const char* option : {"bound", "prior"}) {
    const py::object pairs = k.TakeObject(option);
    if (pairs.is_none()) continue;
    for (const auto& [name, value] : pairs.cast<py::dict>()) {
      const auto [a, b] = value.cast<std::pair<double, double>>();
      ident::FreeParameter& p = find(py::str(name).cast<std::string>(), option);
      if (std::string(option) == "bound") {
        p.lower = a, p.upper = b;
      } else {
        p.prior = ident::Prior{a, b};
      }
    }
  }
  return free;
}

// What is simulated and compared: simulate (a preset or names), outputs, assume {NAME:
// value}, initial_state {NAME: value}.
void TakeModelSetup(Keywords& k, const std::string& model_name, ident::OutputErrorOptions* fit) {
  std::vector<std::string> simulate;
  if (k.Take("simulate", &simulate)) {
    if (simulate.size() == 1)
      fit->simulated_states = ident::SimulationPreset(*ident::MakeIdentModel(model_name), simulate[0]);
    if (fit->simulated_states.empty()) fit->simulated_states = simulate;
  }
  k.Take("outputs", &fit->outputs);
  k.Take("assume", &fit->assumed_states);
  k.Take("initial_state", &fit->initial_states);
}

void TakeInputInterpolation(Keywords& k, ident::InputInterpolation* interpolation) {
  TakeEnum(k, "input_interpolation", interpolation, ident::InputInterpolationToString,
           ident::StringToInputInterpolation);
  bool hold = false;
  if (k.Take("hold_inputs", &hold) && hold) *interpolation = ident::InputInterpolation::kHold;
}

// The output files of a command, by their options: taken from the keywords, then declared
// (checked against the command's inputs, their temporary files opened) before its work.
struct OutputFiles {
  OutputFiles(Keywords& k, const std::vector<const char*>& options) : options(options) {
    for (const char* option : options) {
      std::string path;
      k.Take(option, &path);
      paths.push_back(path);
    }
  }
  void Declare(const std::vector<std::string>& inputs) {
    ForgetInputFilesRead();  // the outputs are checked against this command's inputs
    outputs = std::make_unique<CommandOutputs>(inputs);
    for (std::size_t i = 0; i < options.size(); ++i) files.push_back(outputs->File(OptionName(options[i]), paths[i]));
  }
  std::vector<const char*> options;
  std::vector<std::string> paths;
  std::unique_ptr<CommandOutputs> outputs;
  std::vector<std::ostream*> files;
};

// --- results as arrays ------------------------------------------------------------------------

py::dict EstimateArrays(const std::vector<ident::Estimate>& estimates, const ident::UncertaintyResult& uncertainty) {
  std::vector<std::string> names, units;
  std::vector<double> value, std, cr, insensitivity, lower, upper;
  py::list at_bound;
  for (const ident::Estimate& e : estimates) {
    names.push_back(ident::EstimateLabel(e));
    units.push_back(e.unit);
    value.push_back(e.estimate);
    std.push_back(e.std);
    cr.push_back(e.cr_percent);
    insensitivity.push_back(e.insensitivity_percent);
    lower.push_back(e.lower);
    upper.push_back(e.upper);
    at_bound.append(e.at_bound);
  }
  py::dict out;
  out["names"] = names;
  out["units"] = units;
  out["estimates"] = Array(value);
  out["std"] = Array(std);
  out["cr_percent"] = Array(cr);
  out["insensitivity_percent"] = Array(insensitivity);
  out["lower"] = Array(lower);
  out["upper"] = Array(upper);
  out["at_bound"] = py::array(at_bound);
  const py::ssize_t n = static_cast<py::ssize_t>(estimates.size());
  if (uncertainty.available && uncertainty.correlation.rows() == n) {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c = uncertainty.correlation;
    out["correlation"] = Array(c.data(), {n, n});
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> v = uncertainty.covariance;
    out["covariance"] = Array(v.data(), {n, n});
  } else {
    out["correlation"] = py::none();
    out["covariance"] = py::none();
  }
  return out;
}

// time, segment, then per output its measured and simulated values.
py::tuple TraceTable(const ident::OutputErrorResult& fit) {
  std::vector<LogChannel> columns = {{"time", "s"}, {"segment", "1"}};
  for (const ident::OutputFit& o : fit.outputs) {
    columns.push_back({o.name + "_measured", o.unit});
    columns.push_back({o.name + "_simulated", o.unit});
  }
  std::vector<double> rows;
  const ident::FitTrace& t = fit.trace;
  for (std::size_t k = 0; k < t.time.size(); ++k) {
    rows.push_back(t.time[k]);
    rows.push_back(t.segment[k]);
    for (std::size_t o = 0; o < fit.outputs.size(); ++o) {
      rows.push_back(t.measured[o][k]);
      rows.push_back(t.simulated[o][k]);
    }
  }
  return ColumnTable(columns, rows);
}

py::dict FitArrays(const ident::OutputErrorResult& fit) {
  py::dict out = EstimateArrays(fit.estimates, fit.uncertainty);
  out["trace"] = TraceTable(fit);
  return out;
}

// --- the commands -----------------------------------------------------------------------------

void AddThresholds(Keywords& k, ident::CompatibilityOptions* o) {
  k.Take("segment", &o->segment_s, NC::Positive());
  k.Take("subwindows", &o->subwindows, NC::NonNegative());
  bool no_time_shift = false;
  if (k.Take("no_time_shift", &no_time_shift) && no_time_shift) o->estimate_time_shifts = false;
  k.Take("threads", &o->threads, NC::Positive());
  k.Take("max_time_shift", &o->max_time_shift_s, NC::Positive());
  k.Take("min_scale", &o->min_scale, NC::Positive());
  k.Take("max_scale", &o->max_scale, NC::Positive());
  k.Take("reversed_sign_correlation", &o->reversed_sign_correlation, NC::InRange(-1.0, 1.0));
  k.Take("significance", &o->significance_std, NC::NonNegative());
  k.Take("scale_tolerance", &o->scale_tolerance, NC::NonNegative());
  k.Take("accel_scale_tolerance", &o->accel_scale_tolerance, NC::NonNegative());
  k.Take("rate_bias_tolerance", &o->rate_bias_tolerance_rad_s, NC::NonNegative());
  k.Take("accel_bias_tolerance", &o->accel_bias_tolerance_m_s2, NC::NonNegative());
  k.Take("time_shift_tolerance_s", &o->time_shift_tolerance_s, NC::NonNegative());
  k.Take("time_shift_tolerance", &o->time_shift_tolerance_samples, NC::NonNegative());
  k.Take("common_scale_tolerance", &o->common_scale_tolerance, NC::NonNegative());
  k.Take("vaf_limit", &o->vaf_limit_percent, NC::InRange(0.0, 100.0));
  k.Take("reconstruction_noise_factor", &o->reconstruction_noise_factor, NC::NonNegative());
}

py::tuple CheckLog(const std::string& log, const std::string& mapping, const py::kwargs& kwargs) {
  Keywords k(kwargs, "check_log");
  const ident::LogRequest request = TakeLogRequest(k, {log}, mapping);
  ident::CompatibilityOptions options;
  AddThresholds(k, &options);
  OutputFiles files(k, {"json"});
  k.Finish();
  files.Declare({log, mapping});
  ident::PreparedLog prepared;
  ident::CompatibilityResult check;
  ident::Json json;
  {
    py::gil_scoped_release release;
    prepared = ident::PrepareLog(request);
    check = ident::CheckCompatibility(prepared.uniform, prepared.runs, options);
    json = ident::CompatibilityJson(check, prepared);
    if (files.files[0]) *files.files[0] << JsonText(json, 2) << "\n";
    files.outputs->Commit();
  }
  py::dict arrays;
  arrays["trace"] = TraceTable(check.fit);
  arrays["velocity_trace"] = check.velocity_fit ? py::object(TraceTable(*check.velocity_fit)) : py::object(py::none());
  return py::make_tuple(JsonToPython(json), arrays);
}

// The solver, tolerance and uncertainty options of `heli identify`.
void AddFitOptions(Keywords& k, ident::OutputErrorOptions* fit) {
  std::string loss;
  if (k.Take("loss", &loss)) {
    const std::size_t colon = loss.find(':');
    fit->loss_scale = 1.0;
    if (!ident::StringToLossKind(loss.substr(0, colon), &fit->loss)) {
      throw InputError("--loss: '" + loss + "': expected " + JoinNames(ident::AllNames(ident::LossKindToString)) +
                       " (optionally :scale)");
    }
    if (colon != std::string::npos) {
      char* end = nullptr;
      fit->loss_scale = std::strtod(loss.c_str() + colon + 1, &end);
      if (*end != '\0' || !(fit->loss_scale > 0.0)) {
        throw InputError("--loss: '" + loss + "': the scale after ':' must be a positive number");
      }
    }
  }
  k.Take("segment", &fit->segment_s, NC::Positive());
  k.Take("continuity", &fit->continuity_weight, NC::NonNegative());
  k.Take("substeps", &fit->substeps, NC::InRange(1, 100));
  TakeEnum(k, "derivatives", &fit->derivatives, ident::DerivativeMethodToString, ident::StringToDerivativeMethod);
  k.Take("threads", &fit->threads, NC::Positive());
  k.Take("max_iterations", &fit->max_iterations, NC::NonNegative());
  k.Take("noise_updates", &fit->noise_updates, NC::NonNegative());
  k.Take("noise_tolerance", &fit->noise_update_tolerance, NC::NonNegative());
  k.Take("function_tolerance", &fit->function_tolerance, NC::NonNegative());
  k.Take("gradient_tolerance", &fit->gradient_tolerance, NC::NonNegative());
  k.Take("parameter_tolerance", &fit->parameter_tolerance, NC::NonNegative());
  k.Take("min_residuals_per_unknown", &fit->min_residuals_per_unknown, NC::NonNegative());
  k.Take("min_run_samples", &fit->min_run_samples, NC::AtLeast(2));
  k.Take("min_run_fraction", &fit->min_run_fraction, NC::NonNegative());
  k.Take("strict_bound_margin", &fit->strict_bound_margin, NC::InRange(0.0, 1.0));
  k.Take("min_noise_fraction", &fit->min_noise_fraction, NC::NonNegative());
  k.Take("unobserved_defect_scale", &fit->unobserved_defect_scale, NC::Positive());
  ident::UncertaintyOptions& u = fit->uncertainty;
  k.Take("whiteness_alpha", &u.whiteness_alpha, NC::InRange(0.0, 1.0));
  k.Take("whiteness_lags", &u.whiteness_lags, NC::Positive());
  k.Take("whiteness_max_lag_fraction", &u.whiteness_max_lag_fraction, NC::Positive());
  bool no_correction = false;
  if (k.Take("no_coloured_correction", &no_correction) && no_correction) u.correct_coloured = false;
  k.Take("correction_band", &u.correction_band_std, NC::Positive());
  k.Take("correction_lag_factor", &u.correction_lag_factor, NC::Positive());
  k.Take("correction_min_lags", &u.correction_min_lags, NC::NonNegative());
  k.Take("at_bound_tolerance", &u.at_bound_tolerance, NC::NonNegative());
  k.Take("cr_limit", &u.cr_percent_limit, NC::Positive());
  k.Take("insensitivity_limit", &u.insensitivity_percent_limit, NC::Positive());
  k.Take("correlation_limit", &u.correlation_limit, NC::InRange(0.0, 1.0));
  k.Take("unidentifiable_std", &u.unidentifiable_relative_std, NC::Positive());
  k.Take("combination_component_min", &u.combination_component_min, NC::InRange(0.0, 1.0));
  k.Take("dense_covariance_limit", &u.dense_covariance_limit_bytes, NC::Positive());
}

py::tuple Identify(const std::vector<std::string>& logs, const std::string& mapping,
                   const std::vector<std::string>& params, const py::kwargs& kwargs) {
  Keywords k(kwargs, "identify");
  ident::IdentifyRequest request;
  request.log = TakeLogRequest(k, logs, mapping);
  request.log.hold_out = TakeWindows(k, "hold_out");
  k.Take("model", &request.model);
  k.Take("init", &request.init);
  k.Take("set", &request.set_values);
  TakeEnum(k, "remove_trim", &request.remove_trim, ident::TrimRemovalToString, ident::StringToTrimRemoval);
  bool no_check = false;
  if (k.Take("no_check", &no_check) && no_check) request.check = false;
  ident::OutputErrorOptions& fit = request.fit;
  fit.free_parameters = TakeFreeParameters(k, params);
  TakeModelSetup(k, request.model, &fit);
  k.Take("delays", &fit.delayed_inputs);
  k.Take("delay_init", &fit.initial_delay_s);
  k.Take("delay_min", &fit.delay_lower_s);
  k.Take("delay_max", &fit.delay_upper_s);
  k.Take("output_bias", &fit.output_biases);
  k.Take("segment_input_bias", &fit.segment_bias_inputs);
  k.Take("noise", &fit.noise_std);
  AddFitOptions(k, &fit);
  TakeInputInterpolation(k, &request.input_interpolation);
  request.check_options.threads = fit.threads;
  std::vector<std::string> inputs = logs;
  inputs.push_back(mapping);
  inputs.push_back(request.init);
  OutputFiles files(k, {"params_out", "out"});
  k.Finish();
  files.Declare(inputs);
  ident::IdentifyReport report;
  ident::Json json;
  {
    py::gil_scoped_release release;
    report = ident::RunIdentification(request);
    json = ident::FitJson(report);
    if (files.files[0]) {
      *files.files[0] << ident::ParameterFileYaml(report, ident::ParameterSetNameOf(files.paths[0]));
    }
    if (files.files[1]) *files.files[1] << JsonText(json, 2) << "\n";
    files.outputs->Commit();
  }
  py::dict arrays = FitArrays(report.fit);
  arrays["validation_trace"] = report.validation ? py::object(TraceTable(*report.validation)) : py::object(py::none());
  return py::make_tuple(JsonToPython(json), arrays);
}

py::tuple Validate(const std::vector<std::string>& logs, const std::string& mapping, const py::kwargs& kwargs) {
  Keywords k(kwargs, "validate");
  ident::ValidateRequest request;
  request.log = TakeLogRequest(k, logs, mapping);
  k.Take("params", &request.parameters);
  k.Take("model", &request.model);
  k.Take("delay", &request.delays_s);
  TakeModelSetup(k, request.model, &request.fit);
  TakeEnum(k, "remove_trim", &request.remove_trim, ident::TrimRemovalToString, ident::StringToTrimRemoval);
  k.Take("segment", &request.segment_s, NC::NonNegative());
  k.Take("substeps", &request.fit.substeps, NC::InRange(1, 100));
  TakeInputInterpolation(k, &request.input_interpolation);
  k.Take("threads", &request.fit.threads, NC::Positive());
  request.fit.compute_uncertainty = false;
  std::vector<std::string> inputs = logs;
  inputs.push_back(mapping);
  inputs.push_back(request.parameters);
  OutputFiles files(k, {"json"});
  k.Finish();
  files.Declare(inputs);
  ident::ValidationReport report;
  ident::Json json;
  {
    py::gil_scoped_release release;
    report = ident::RunValidation(request);
    json = ident::ValidationJson(report);
    if (files.files[0]) *files.files[0] << JsonText(json, 2) << "\n";
    files.outputs->Commit();
  }
  py::dict arrays;
  arrays["trace"] = TraceTable(report.result);
  arrays["acceptable"] = ident::PredictionAcceptable(report.result.outputs);
  return py::make_tuple(JsonToPython(json), arrays);
}

// Per pair: frequency_rad_s, magnitude_db, phase_deg, coherence, random_error and
// multiple_coherence, with the pair's input, output and units.
py::list ResponseTables(const ident::SpectralResult& result) {
  py::list pairs;
  for (std::size_t p = 0; p < result.set.pairs.size(); ++p) {
    const ident::FrequencyResponse& r = result.set.pairs[p];
    const std::vector<LogChannel> columns = {{"frequency_rad_s", "rad/s"}, {"magnitude_db", "dB"},
                                             {"phase_deg", "deg"},         {"coherence", "1"},
                                             {"random_error", "1"},        {"multiple_coherence", "1"}};
    const std::vector<double> db = r.MagnitudeDb(), phase = r.PhaseDeg();
    std::vector<double> rows;
    for (std::size_t i = 0; i < r.frequency_rad_s.size(); ++i) {
      for (const double v : {r.frequency_rad_s[i], db[i], phase[i], r.coherence[i], r.random_error[i],
                             result.multiple_coherence[p][i]}) {
        rows.push_back(v);
      }
    }
    pairs.append(
        py::make_tuple(ColumnTable(columns, rows),
                       py::dict(py::arg("input") = r.input, py::arg("output") = r.output,
                                py::arg("input_unit") = r.input_unit, py::arg("output_unit") = r.output_unit)));
  }
  return pairs;
}

py::tuple FreqResponse(const std::string& log, const std::string& mapping, const std::vector<std::string>& inputs,
                       const std::vector<std::string>& outputs, const py::kwargs& kwargs) {
  Keywords k(kwargs, "freq_response");
  ident::FrequencyResponseRequest request;
  request.log = TakeLogRequest(k, {log}, mapping);
  request.inputs = inputs;
  request.outputs = outputs;
  std::string conditioning = "siso";
  if (k.Take("conditioning", &conditioning) && conditioning != "siso" && conditioning != "miso") {
    throw InputError("--conditioning: '" + conditioning + "' is not one of siso, miso");
  }
  request.options.conditioning = conditioning == "miso" ? ident::Conditioning::kMiso : ident::Conditioning::kSiso;
  k.Take("time_range_s", &request.time_range_s);
  k.Take("frequency_range_rad_s", &request.frequency_range_rad_s);
  ident::SpectralOptions& o = request.options;
  k.Take("window_s", &o.window_s);
  k.Take("windows", &o.automatic_windows, NC::InRange(1, ident::kMaxSpectralWindows));
  k.Take("longest_window_fraction", &o.longest_window_fraction, NC::InRange(1e-3, 0.5));
  k.Take("shortest_window_ratio", &o.shortest_window_ratio, NC::InRange(1e-3, 1.0));
  k.Take("overlap", &o.overlap, NC::InRange(0.0, 0.9));
  k.Take("min_periods", &o.min_periods_per_window, NC::InRange(0.5, 100.0));
  k.Take("frequency_points", &o.frequency_points, NC::InRange(2, ident::kMaxFrequencyPoints));
  k.Take("fft_padding", &o.fft_padding, NC::InRange(1, 64));
  k.Take("min_reciprocal_condition", &o.min_reciprocal_condition, NC::InRange(0.0, 1.0));
  OutputFiles files(k, {"json"});
  k.Finish();
  files.Declare({log, mapping});
  ident::FrequencyResponseReport report;
  std::string text;
  ident::Json json;
  {
    py::gil_scoped_release release;
    report = ident::RunFrequencyResponses(request);
    json = ident::FrequencyResponseReportJson(report);
    text = JsonText(json, 1) + "\n";
    if (files.files[0]) *files.files[0] << text;
    files.outputs->Commit();
  }
  py::dict arrays;
  arrays["pairs"] = ResponseTables(report.result);
  arrays["text"] = text;
  arrays["path"] = files.paths[0].empty() ? py::object(py::none()) : py::object(py::str(files.paths[0]));
  return py::make_tuple(JsonToPython(json), arrays);
}

py::tuple FreqFit(const std::string& responses, const std::vector<std::string>& params, const py::kwargs& kwargs) {
  Keywords k(kwargs, "freq_fit");
  ident::FrequencyFitRequest request;
  request.responses_path = responses;
  k.Take("model", &request.model);
  k.Take("init", &request.init);
  k.Take("set", &request.set_values);
  ident::FrequencyFitOptions& o = request.options;
  o.free_parameters = TakeFreeParameters(k, params);
  std::vector<std::string> pairs;
  if (k.Take("pairs", &pairs)) {
    for (const std::string& pair : pairs) {
      const std::size_t slash = pair.find('/');
      if (slash == std::string::npos || slash == 0 || slash + 1 == pair.size()) {
        throw InputError("--pairs " + pair + ": expected INPUT/OUTPUT (for example delta_lat/roll_rate)");
      }
      o.pairs.push_back(ident::PairRange{pair.substr(0, slash), pair.substr(slash + 1)});
    }
  }
  const py::object ranges = k.TakeObject("range");
  if (!ranges.is_none()) {
    for (const auto& [name, value] : ranges.cast<py::dict>()) {
      const std::string pair = py::str(name).cast<std::string>();
      const auto [lo, hi] = value.cast<std::pair<double, double>>();
      ident::PairRange* target = nullptr;
      for (ident::PairRange& p : o.pairs) {
        if (p.input + "/" + p.output == pair) target = &p;
      }
      const std::string text = "--range " + pair + "=" + FormatNumber(lo, 6) + ":" + FormatNumber(hi, 6);
      if (target == nullptr) throw InputError(text + ": the pair is not among --pairs");
      if (!(lo >= 0.0 && lo < hi)) throw InputError(text + ": expected 0 <= LO < HI [rad/s]");
      target->min_rad_s = lo;
      target->max_rad_s = hi;
    }
  }
  k.Take("delays", &o.delayed_inputs);
  k.Take("delay_init", &o.initial_delay_s);
  k.Take("delay_min", &o.delay_lower_s);
  k.Take("delay_max", &o.delay_upper_s);
  std::vector<double> trim_velocity;
  if (k.Take("trim_velocity", &trim_velocity)) {
    if (trim_velocity.size() != 3) throw InputError("--trim-velocity: expected VN,VE,VD [m/s]");
    o.trim = ident::TrimRequest{trim_velocity[0], trim_velocity[1], trim_velocity[2]};
  }
  k.Take("min_coherence", &o.min_coherence, NC::InRange(0, 1));
  k.Take("points_per_decade", &o.points_per_decade, NC::Positive());
  k.Take("magnitude_weight", &o.magnitude_weight, NC::NonNegative());
  k.Take("phase_weight", &o.phase_weight, NC::NonNegative());
  k.Take("min_points", &o.min_points, NC::AtLeast(1));
  TakeEnum(k, "derivatives", &o.derivatives, ident::FrequencyDerivativesToString, ident::StringToFrequencyDerivatives);
  k.Take("difference_step", &o.difference_step, NC::Positive());
  k.Take("max_iterations", &o.max_iterations, NC::NonNegative());
  k.Take("function_tolerance", &o.function_tolerance, NC::NonNegative());
  k.Take("gradient_tolerance", &o.gradient_tolerance, NC::NonNegative());
  k.Take("parameter_tolerance", &o.parameter_tolerance, NC::NonNegative());
  k.Take("average_cost_limit", &o.average_cost_limit, NC::Positive());
  k.Take("pair_cost_limit", &o.pair_cost_limit, NC::Positive());
  k.Take("cr_limit", &o.uncertainty.cr_percent_limit, NC::Positive());
  k.Take("insensitivity_limit", &o.uncertainty.insensitivity_percent_limit, NC::Positive());
  k.Take("correlation_limit", &o.uncertainty.correlation_limit, NC::InRange(0, 1));
  OutputFiles files(k, {"params_out", "json"});
  k.Finish();
  files.Declare({responses, request.init});
  ident::FrequencyFitRun run;
  nlohmann::ordered_json json;
  {
    py::gil_scoped_release release;
    run = ident::RunFrequencyFit(request);
    json = ident::FrequencyFitJson(run);
    if (files.files[0]) {
      *files.files[0] << ident::FrequencyFitParameterFileYaml(run, ident::ParameterSetNameOf(files.paths[0]));
    }
    if (files.files[1]) *files.files[1] << JsonText(json, 2) << "\n";
    files.outputs->Commit();
  }
  py::dict arrays = EstimateArrays(run.result.estimates, run.result.uncertainty);
  py::list fitted;
  for (const ident::FittedPair& p : run.result.pairs) {
    const std::vector<LogChannel> columns = {{"frequency_rad_s", "rad/s"}, {"magnitude_db", "dB"},
                                             {"phase_deg", "deg"},         {"coherence", "1"},
                                             {"model_magnitude_db", "dB"}, {"model_phase_deg", "deg"}};
    std::vector<double> rows;
    const ident::FrequencyPoints& pts = p.points;
    for (std::size_t i = 0; i < pts.frequency_rad_s.size(); ++i) {
      for (const double v : {pts.frequency_rad_s[i], pts.magnitude_db[i], pts.phase_deg[i], pts.coherence[i],
                             p.model_magnitude_db[i], p.model_phase_deg[i]}) {
        rows.push_back(v);
      }
    }
    fitted.append(py::make_tuple(
        ColumnTable(columns, rows),
        py::dict(py::arg("input") = p.input, py::arg("output") = p.output, py::arg("input_unit") = p.input_unit,
                 py::arg("output_unit") = p.output_unit, py::arg("cost") = p.cost)));
  }
  arrays["pairs"] = fitted;
  return py::make_tuple(JsonToPython(json), arrays);
}

}  // namespace

void AddIdentificationBindings(py::module_& m) {
  m.def("_read_log", &ReadLog, py::arg("log"), py::arg("mapping"), py::arg("resample"), py::arg("sample_rate"));
  m.def("log_info", &LogInfo, py::arg("log"),
        "what `heli log-info --json` reports of a PX4 ULog log: topics (instance, samples, rate, fields), info, "
        "parameters, messages, dropouts, warnings");
  m.def("_check_log", &CheckLog, py::arg("log"), py::arg("mapping"));
  m.def("_identify", &Identify, py::arg("logs"), py::arg("mapping"), py::arg("params"));
  m.def("_validate", &Validate, py::arg("logs"), py::arg("mapping"));
  m.def("_freq_response", &FreqResponse, py::arg("log"), py::arg("mapping"), py::arg("inputs"), py::arg("outputs"));
  m.def("_freq_fit", &FreqFit, py::arg("responses"), py::arg("params"));
  m.attr("SIGNAL_TABLE") = [] {
    py::list list;
    for (const ident::SignalInfo& s : ident::KnownSignals()) list.append(py::make_tuple(s.name, s.unit, s.description));
    return list;
  }();
}

}  // namespace python
}  // namespace heli
