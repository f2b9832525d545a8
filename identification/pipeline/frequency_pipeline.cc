#include "identification/pipeline/frequency_pipeline.h"

#include <algorithm>
#include <memory>

#include "identification/logs/signals.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"

namespace heli {
namespace ident {
namespace {

using Json = nlohmann::ordered_json;

// The log's signals named in `names` (--inputs or --outputs), with their SI units.
std::vector<std::string> Signals(const UniformLog& log, const std::vector<std::string>& names,
                                 const std::string& option, std::vector<std::string>* units) {
  if (names.empty()) throw InputError(option + ": name at least one signal");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    if (std::find(names.begin(), names.begin() + i, name) != names.begin() + i) {
      throw InputError(option + ": '" + name + "' is listed twice");
    }
    const SignalInfo* info = FindSignal(name);
    if (info == nullptr) {
      throw InputError(option + ": '" + name + "' is not a known signal (known: " + KnownSignalList() + ")");
    }
    if (log.Find(name) == nullptr) {
      throw InputError(option + ": the log " + log.path + " has no signal '" + name +
                       "' (it has: " + JoinNames(log.names) + ")");
    }
    units->push_back(info->unit);
  }
  return names;
}

std::vector<std::pair<int, int>> SelectTimeRange(const UniformLog& log, const std::vector<double>& range) {
  if (range.empty()) return SelectRuns(log, {});
  const double begin = log.time(0), end = log.time(log.size - 1), slack = 0.5 * log.dt;
  if (range.size() != 2 || !(range[0] < range[1])) {
    throw InputError("--time-range-s: expected A,B in seconds with A < B");
  }
  if (range[0] < begin - slack || range[1] > end + slack) {
    throw InputError("--time-range-s " + FormatNumber(range[0], 6) + "," + FormatNumber(range[1], 6) +
                     ": outside the log " + log.path + ", which spans " + FormatNumber(begin, 6) + " to " +
                     FormatNumber(end, 6) + " s");
  }
  return SelectRuns(log, {TimeWindow{range[0], range[1]}});
}

}  // namespace

FrequencyResponseReport RunFrequencyResponses(const FrequencyResponseRequest& request) {
  FrequencyResponseReport report;
  report.request = request;
  PreparedLog prepared = PrepareLog(request.log);
  report.notes = prepared.notes;
  UniformLog log = std::move(prepared.uniform);  // one copy of the resampled log, not two
  report.dt = log.dt;
  report.runs = SelectTimeRange(log, request.time_range_s);
  if (report.runs.empty()) throw InputError("--time-range-s: no valid samples of " + log.path + " in the range");
  for (const auto& r : report.runs) report.samples += r.second;

  SpectralData data;
  data.dt = log.dt;
  data.runs = report.runs;
  data.input_names = Signals(log, request.inputs, "--inputs", &data.input_units);
  data.output_names = Signals(log, request.outputs, "--outputs", &data.output_units);
  std::vector<std::string> all = data.input_names;
  all.insert(all.end(), data.output_names.begin(), data.output_names.end());
  RemoveRunMeans(all, report.runs, &log);  // trims: each run's mean
  for (const std::string& n : data.input_names) data.inputs.push_back(log.Find(n));
  for (const std::string& n : data.output_names) data.outputs.push_back(log.Find(n));

  report.options = request.options;
  if (!request.frequency_range_rad_s.empty()) {
    const std::vector<double>& f = request.frequency_range_rad_s;
    if (f.size() != 2 || !(f[0] > 0.0 && f[0] < f[1])) {
      throw InputError("--frequency-range-rad-s: expected LO,HI in rad/s with 0 < LO < HI");
    }
    report.options.frequency_min_rad_s = f[0];
    report.options.frequency_max_rad_s = f[1];
  }
  report.result = EstimateFrequencyResponses(data, report.options);
  report.result.set.log_path = request.log.log_path;
  report.result.set.mapping_path = request.log.mapping_path;
  report.result.set.sample_rate_hz = 1.0 / log.dt;
  return report;
}

Json FrequencyResponseReportJson(const FrequencyResponseReport& report) {
  const SpectralResult& result = report.result;
  Json json = FrequencyResponseSetJson(result.set);
  for (std::size_t p = 0; p < result.set.pairs.size(); ++p) {
    json["pairs"][p]["multiple_coherence"] = result.multiple_coherence[p];
    json["pairs"][p]["excluded_frequency_rad_s"] = result.excluded_frequency_rad_s[p];
  }
  Json windows = Json::array();
  for (const SpectralWindow& w : result.windows) {
    windows.push_back({{"length_s", w.length_s},
                       {"samples", w.samples},
                       {"segments", w.segments},
                       {"independent_averages", w.independent_averages},
                       {"fft_length", w.fft_length},
                       {"min_frequency_rad_s", w.min_frequency_rad_s}});
  }
  json["settings"] = {{"window", "hann"},
                      {"overlap", report.options.overlap},
                      {"composite", "inverse-random-error-variance weighted mean of the windows' spectral matrices"},
                      {"trim_removal", "mean of each selected run, and of each segment"},
                      {"time_range_s", report.request.time_range_s},
                      {"lowpass_hz", report.request.log.lowpass_hz},
                      {"min_reciprocal_condition", report.options.min_reciprocal_condition},
                      {"windows", windows}};
  json["warnings"] = result.warnings;
  return json;
}

FrequencyFitRun RunFrequencyFit(const FrequencyFitRequest& request) {
  FrequencyFitRun run;
  run.responses_path = request.responses_path;
  run.set = ReadFrequencyResponseSet(request.responses_path);
  const std::unique_ptr<IdentModel> model = MakeIdentModel(request.model);
  run.init = LoadIdentModelParameters(*model, request.init.empty() ? model->default_parameter_set() : request.init);
  SetStartValues(*model, request.set_values, &run.init);
  run.options = request.options;
  run.options.initial_parameters = run.init.values;
  run.result = FitFrequencyResponses(*model, run.set, run.options);
  return run;
}

}  // namespace ident
}  // namespace heli
