#include "runtime/campaign/campaign_results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "runtime/campaign/campaign_metrics.h"
#include "runtime/campaign/campaign_statistics.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/atomic_file.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/input_file.h"
#include "runtime/io/json_input.h"
#include "runtime/io/json_text.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kManifest = "campaign.json";
constexpr const char* kJournal = "runs.partial.csv";
constexpr const char* kRuns = "runs.csv";
constexpr const char* kSummary = "summary.json";
constexpr const char* kFormat = "heli campaign results 1";
constexpr double kConfidence = 0.95;
constexpr int kMaxShards = 100000;

std::string In(const std::string& directory, const char* file) { return directory + "/" + file; }
bool Exists(const std::string& path) { return std::filesystem::exists(path); }

std::string Hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// The fields of one CSV line (RFC 4180 quoting); false if a quote is not closed.
bool SplitCsv(const std::string& line, std::vector<std::string>* fields) {
  fields->assign(1, "");
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields->back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields->back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields->emplace_back();
    } else {
      fields->back() += c;
    }
  }
  return !quoted;
}

std::string Number(double value) { return std::isnan(value) ? "" : FormatDouble(value); }

// A number of the table ("" is NaN); false if it is not one.
bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) {
    *value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return *end == '\0' && !std::isnan(*value);
}

// The manifest of a campaign's results (shard included).
std::string ManifestJson(const Campaign& campaign, const CampaignShard& shard) {
  Json out;
  out["format"] = kFormat;
  out["campaign"] = campaign.spec().name;
  out["fingerprint"] = Hex(campaign.fingerprint());
  out["runs"] = campaign.runs();
  out["shard"] = {{"index", shard.index}, {"count", shard.count}};
  out["spec"] = Json::parse(campaign.canonical_spec());
  Json files = Json::array();
  for (const auto& [path, hash] : campaign.files()) {
    files.push_back({{"file", std::filesystem::path(path).filename().string()}, {"fnv1a64", Hex(hash)}});
  }
  out["files"] = files;
  return JsonText(out, 2) + "\n";
}

void CheckManifestJson(const Campaign& campaign, const std::string& path, const Json& m, const CampaignShard& shard);

// Throws unless the manifest at `path` is this campaign's, shard `shard`.
void CheckManifest(const Campaign& campaign, const std::string& path, const CampaignShard& shard) {
  const Json m = LoadJsonFile(path, "campaign manifest");
  try {
    CheckManifestJson(campaign, path, m, shard);
  } catch (const nlohmann::json::exception& e) {
    // A value of another type than the manifest's ("shard": {"index": "0"}).
    throw InputError(path + ": not a heli campaign manifest (" + std::string(e.what()) + ")");
  }
}

void CheckManifestJson(const Campaign& campaign, const std::string& path, const Json& m, const CampaignShard& shard) {
  if (!m.is_object() || m.value("format", "") != kFormat || !m.contains("fingerprint") || !m.contains("shard")) {
    throw InputError(path + ": not a heli campaign manifest (format '" + std::string(kFormat) + "')");
  }
  const std::string theirs = m["fingerprint"].is_string() ? m["fingerprint"].get<std::string>() : "";
  if (theirs != Hex(campaign.fingerprint())) {
    throw InputError(path + ": holds the results of another campaign ('" + m.value("campaign", "?") +
                     "', fingerprint " + theirs + "; this one is '" + campaign.spec().name + "', fingerprint " +
                     Hex(campaign.fingerprint()) +
                     ": its specification, samples, overrides or files differ); nothing was written: choose "
                     "another --out");
  }
  const Json& s = m["shard"];
  if (!s.is_object() || s.value("index", -1) != shard.index || s.value("count", -1) != shard.count) {
    throw InputError(path + ": holds shard " + JsonText(s) + " of this campaign, not " + std::to_string(shard.index) +
                     "/" + std::to_string(shard.count) + "; nothing was written: choose another --out");
  }
}

// Every row of a runs table at `path` (runs.csv or the journal).  `torn_end_allowed`: a
// last line without its line break (a write cut short) is dropped.
std::vector<RunRecord> ReadRunsTable(const Campaign& campaign, const std::string& path, bool torn_end_allowed) {
  RejectDirectory(path, "CSV");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::string header = RunsCsvHeader(campaign);
  if (text.compare(0, header.size(), header) != 0) {
    throw InputError(path + ":1: the header is not this campaign's (columns: " + header.substr(0, header.size() - 1) +
                     ")");
  }
  std::vector<RunRecord> records;
  size_t at = header.size();
  for (int line = 2; at < text.size(); ++line) {
    const size_t end = text.find('\n', at);
    if (end == std::string::npos) {
      if (torn_end_allowed) break;
      throw InputError(path + ":" + std::to_string(line) + ": the last row is cut short");
    }
    records.push_back(ParseRunsCsvRow(campaign, text.substr(at, end + 1 - at), path + ":" + std::to_string(line)));
    at = end + 1;
  }
  return records;
}

// The statistics of one metric over `values` (the finite ones), with each input's
// influence.
Json MetricStatistics(const std::vector<double>& values, const std::vector<std::vector<double>>& inputs,
                      const std::vector<std::string>& input_names);

// Spearman correlations of `outcome` with each input, strongest first (constant inputs left out).
Json Influence(const std::vector<double>& outcome, const std::vector<std::vector<double>>& inputs,
               const std::vector<std::string>& input_names) {
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t k = 0; k < inputs.size(); ++k) {
    const double rho = SpearmanCorrelation(inputs[k], outcome);
    if (!std::isnan(rho)) ranked.emplace_back(rho, k);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return std::fabs(a.first) > std::fabs(b.first); });
  Json list = Json::array();
  for (const auto& [rho, k] : ranked) list.push_back({{"input", input_names[k]}, {"spearman", rho}});
  return list;
}

Json MetricStatistics(const std::vector<double>& values, const std::vector<std::vector<double>>& inputs,
                      const std::vector<std::string>& input_names) {
  std::vector<double> finite, sorted;
  std::vector<std::vector<double>> finite_inputs(inputs.size());
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    finite.push_back(values[i]);
    for (size_t k = 0; k < inputs.size(); ++k) finite_inputs[k].push_back(inputs[k][i]);
  }
  Json out;
  out["runs"] = finite.size();
  if (finite.empty()) return out;
  sorted = finite;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (const double v : finite) sum += v;
  out["mean"] = sum / static_cast<double>(finite.size());
  out["min"] = sorted.front();
  for (const auto& [name, p] :
       {std::pair<const char*, double>{"p5", 0.05}, {"p50", 0.5}, {"p95", 0.95}, {"p99", 0.99}}) {
    out[name] = Percentile(sorted, p);
  }
  out["max"] = sorted.back();
  out["influence"] = Influence(finite, finite_inputs, input_names);
  return out;
}

// {count, fraction, ci95} of `count` among `trials`.
Json Proportion(std::int64_t count, std::int64_t trials) {
  const ProportionInterval ci = ClopperPearson(count, trials, kConfidence);
  return {{"count", count},
          {"fraction", static_cast<double>(count) / static_cast<double>(trials)},
          {"ci95", {ci.lower, ci.upper}}};
}

Json GroupSummary(const Campaign& campaign, const std::vector<const RunRecord*>& runs) {
  const std::vector<ValueColumn>& columns = campaign.value_columns();
  std::vector<std::string> input_names;
  std::vector<std::vector<double>> inputs_all, inputs_flown;  // per influence column: every run, runs not diverged
  std::vector<size_t> influence_columns;
  for (size_t c = 0; c < columns.size(); ++c) {
    if (!columns[c].influence) continue;
    influence_columns.push_back(c);
    input_names.push_back(columns[c].name);
  }
  inputs_all.resize(influence_columns.size());
  inputs_flown.resize(influence_columns.size());
  const std::vector<std::string>& metric_names = CampaignMetricNames();
  std::vector<std::vector<double>> metrics(metric_names.size());
  std::vector<double> failed;
  std::int64_t diverged = 0, failures = 0;
  std::vector<std::int64_t> exceeded(campaign.spec().failure.size(), 0);
  for (const RunRecord* r : runs) {
    const std::vector<DispersedValue> values = campaign.sampler().Values(campaign.Key(r->run).sample);
    const bool fails = RunFailed(campaign, *r);
    failures += fails;
    failed.push_back(fails ? 1.0 : 0.0);
    for (size_t k = 0; k < influence_columns.size(); ++k) {
      const ValueColumn& col = columns[influence_columns[k]];
      const double x = values[col.dispersion].components[col.component];
      inputs_all[k].push_back(x);
      if (!r->diverged) inputs_flown[k].push_back(x);
    }
    for (size_t c = 0; c < campaign.spec().failure.size(); ++c) {
      const FailureCriterion& criterion = campaign.spec().failure[c];
      exceeded[c] += r->diverged || r->metrics[FindCampaignMetric(criterion.metric)] > criterion.limit;
    }
    if (r->diverged) {
      ++diverged;
      continue;
    }
    for (size_t m = 0; m < metric_names.size(); ++m) metrics[m].push_back(r->metrics[m]);
  }
  const std::int64_t n = static_cast<std::int64_t>(runs.size());
  Json out;
  out["runs"] = n;
  out["failed"] = Proportion(failures, n);
  out["diverged"] = Proportion(diverged, n);
  Json by_criterion = Json::object();
  for (size_t c = 0; c < campaign.spec().failure.size(); ++c) {
    const FailureCriterion& criterion = campaign.spec().failure[c];
    Json j = Proportion(exceeded[c], n);
    j["limit"] = criterion.limit;
    by_criterion[criterion.metric] = j;
  }
  out["exceeded"] = by_criterion;
  out["failure_influence"] = Influence(failed, inputs_all, input_names);
  Json metric_json = Json::object();
  for (size_t m = 0; m < metric_names.size(); ++m) {
    Json stats = MetricStatistics(metrics[m], inputs_flown, input_names);
    if (stats["runs"].get<size_t>() > 0) metric_json[metric_names[m]] = stats;
  }
  out["metrics"] = metric_json;
  return out;
}

// Writes `content` to `path` unless it would replace a file of another campaign: only
// within a directory already checked.
void WriteResult(const std::string& path, const std::string& content) { WriteFileAtomically(path, content); }

// Throws if `directory` holds campaign results of any kind (a fresh start must not replace them).
void RefuseResults(const std::string& directory, const std::string& why) {
  for (const char* file : {kManifest, kJournal, kRuns, kSummary}) {
    if (Exists(In(directory, file))) {
      throw InputError(In(directory, file) + ": " + why + "; nothing was written: choose another --out" +
                       (std::string(file) == kManifest ? "" : " (or remove it)"));
    }
  }
}

void CreateDirectory(const std::string& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error || !std::filesystem::is_directory(directory)) {
    throw InputError(directory + ": cannot create the results directory (" + error.message() + ")");
  }
}

void WriteRunsAndSummary(const Campaign& campaign, const std::string& directory, const std::vector<RunRecord>& sorted,
                         bool whole) {
  std::string table = RunsCsvHeader(campaign);
  for (const RunRecord& r : sorted) table += RunsCsvRow(campaign, r);
  // Both prepared before either is renamed into place.
  AtomicFileWriter runs(In(directory, kRuns));
  runs.stream() << table;
  if (whole) {
    AtomicFileWriter summary(In(directory, kSummary));
    summary.stream() << CampaignSummaryJson(campaign, sorted);
    runs.Commit();
    summary.Commit();
  } else {
    runs.Commit();
  }
}

}  // namespace

CampaignShard ParseCampaignShard(const std::string& text, const std::string& option) {
  CampaignShard shard;
  char slash = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &shard.index, &slash, &shard.count, &rest) != 3 || slash != '/' ||
      shard.count < 1 || shard.count > kMaxShards || shard.index < 0 || shard.index >= shard.count) {
    throw InputError(option + " " + text + ": expected K/N with 0 <= K < N <= " + std::to_string(kMaxShards) +
                     " (e.g. $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)");
  }
  return shard;
}

std::string RunsCsvHeader(const Campaign& campaign) {
  std::string header = "run,sample,scenario,controller";
  for (const ValueColumn& c : campaign.value_columns()) header += "," + CsvField(c.name);
  for (const std::string& m : CampaignMetricNames()) header += "," + m;
  return header + ",diverged,divergence_time_s,failed,cause\n";
}

bool RunFailed(const Campaign& campaign, const RunRecord& record) {
  if (record.diverged) return true;
  for (const FailureCriterion& c : campaign.spec().failure) {
    if (record.metrics[FindCampaignMetric(c.metric)] > c.limit) return true;
  }
  return false;
}

std::string RunsCsvRow(const Campaign& campaign, const RunRecord& record) {
  const Campaign::RunKey key = campaign.Key(record.run);
  const std::vector<DispersedValue> values = campaign.sampler().Values(key.sample);
  std::string row = std::to_string(record.run) + "," + std::to_string(key.sample) + "," +
                    CsvField(campaign.scenario_name(key.scenario)) + "," +
                    CsvField(campaign.controller(key.controller).label);
  for (const ValueColumn& c : campaign.value_columns()) {
    const DispersedValue& v = values[c.dispersion];
    row += "," + (v.components.size() == 3 ? FormatDouble(v.components[c.component]) : CsvField(v.text));
  }
  for (const double m : record.metrics) row += "," + Number(m);
  row += std::string(",") + (record.diverged ? "1" : "0") + "," + Number(record.divergence_time_s) + "," +
         (RunFailed(campaign, record) ? "1" : "0") + "," + CsvField(record.cause);
  return row + "\n";
}

RunRecord ParseRunsCsvRow(const Campaign& campaign, const std::string& row, const std::string& where) {
  const std::string line = !row.empty() && row.back() == '\n' ? row.substr(0, row.size() - 1) : row;
  std::vector<std::string> fields;
  const size_t metrics = CampaignMetricNames().size();
  const size_t first_metric = 4 + campaign.value_columns().size();
  const size_t expected = first_metric + metrics + 4;
  if (!SplitCsv(line, &fields) || fields.size() != expected) {
    throw InputError(where + ": expected " + std::to_string(expected) + " fields, got " +
                     std::to_string(fields.size()) + " (not a row of this campaign)");
  }
  RunRecord record;
  char* end = nullptr;
  record.run = std::strtoll(fields[0].c_str(), &end, 10);
  if (fields[0].empty() || *end != '\0' || record.run < 0 || record.run >= campaign.runs()) {
    throw InputError(where + ": run '" + fields[0] + "' is not a run of this campaign (0 .. " +
                     std::to_string(campaign.runs() - 1) + ")");
  }
  record.metrics.resize(metrics);
  for (size_t m = 0; m < metrics; ++m) {
    if (!ParseNumber(fields[first_metric + m], &record.metrics[m])) {
      throw InputError(where + ": " + CampaignMetricNames()[m] + ": '" + fields[first_metric + m] +
                       "' is not a number");
    }
  }
  const size_t tail = first_metric + metrics;
  record.diverged = fields[tail] == "1";
  if (!ParseNumber(fields[tail + 1], &record.divergence_time_s)) {
    throw InputError(where + ": divergence_time_s: '" + fields[tail + 1] + "' is not a number");
  }
  record.cause = fields[tail + 3];
  if (RunsCsvRow(campaign, record) != line + "\n") {
    throw InputError(where + ": run " + fields[0] +
                     " does not match this campaign (its sample values, scenario, controller or failure differ)");
  }
  return record;
}

std::string CampaignSummaryJson(const Campaign& campaign, const std::vector<RunRecord>& records) {
  const CampaignSpec& spec = campaign.spec();
  Json out;
  out["campaign"] = spec.name;
  out["fingerprint"] = Hex(campaign.fingerprint());
  out["runs"] = static_cast<std::int64_t>(records.size());
  out["samples"] = campaign.sampler().total_samples();
  out["grid_points"] = campaign.sampler().grid_points();
  out["replicates"] = spec.samples;
  out["seed"] = spec.seed;
  out["sampling"] = spec.latin_hypercube ? "latin_hypercube" : "random";
  Json limits = Json::object();
  for (const FailureCriterion& c : spec.failure) limits[c.metric] = c.limit;
  out["failure_criteria"] = {
      {"description",
       "a run fails when it diverges (or its simulation fails numerically) or when a metric exceeds its limit; "
       "a diverged run counts as exceeding every limit"},
      {"limits", limits}};
  out["statistics"] = {
      {"intervals", "Clopper-Pearson (exact binomial) two-sided 95 % confidence intervals"},
      {"metrics",
       "over the runs that did not diverge: mean, min, max, percentiles p5 p50 p95 p99 by linear interpolation "
       "(R type 7)"},
      {"influence",
       "Spearman rank correlation of each dispersed input (a choice by its value or index; seeds left out) with "
       "the metric over the runs that did not diverge, or with failure (0/1) over every run; strongest first; "
       "|rho| above about 2/sqrt(runs) is unlikely by chance"}};
  Json groups = Json::array();
  for (int s = 0; s < campaign.scenarios(); ++s) {
    for (int c = 0; c < campaign.controllers(); ++c) {
      std::vector<const RunRecord*> runs;
      for (const RunRecord& r : records) {
        const Campaign::RunKey key = campaign.Key(r.run);
        if (key.scenario == s && key.controller == c) runs.push_back(&r);
      }
      if (runs.empty()) continue;
      Json g;
      g["scenario"] = campaign.scenario_name(s);
      g["controller"] = campaign.controller(c).label;
      g.update(GroupSummary(campaign, runs));
      groups.push_back(g);
    }
  }
  out["groups"] = groups;
  return JsonText(out, 2) + "\n";
}

CampaignResults::CampaignResults(const Campaign& campaign, const std::string& directory, bool resume,
                                 CampaignShard shard)
    : campaign_(campaign), directory_(directory), shard_(shard), have_(campaign.runs(), 0) {
  // No result file may replace a file the campaign reads (the campaign file, its scenarios,
  // gains, presets ...).
  std::vector<std::string> inputs = {campaign.spec().path};
  for (const auto& [path, hash] : campaign.files()) inputs.push_back(path);
  for (const char* file : {kManifest, kJournal, kRuns, kSummary}) {
    for (const std::string& input : inputs) {
      if (SameFile(In(directory, file), input)) {
        throw InputError("--out " + directory + ": " + In(directory, file) +
                         " is an input of this campaign; an output must not overwrite an input (nothing was "
                         "written)");
      }
    }
  }
  const std::string manifest = In(directory, kManifest);
  resumed_ = Exists(manifest);
  if (resumed_) {
    CheckManifest(campaign, manifest, shard);
    if (!resume) {
      throw InputError(directory +
                       ": already holds this campaign's results; --resume continues them (nothing was "
                       "written)");
    }
    if (Exists(In(directory, kRuns)) && !Exists(In(directory, kJournal))) {
      records_ = ReadRunsTable(campaign, In(directory, kRuns), false);
    } else if (Exists(In(directory, kJournal))) {
      ReadJournal(In(directory, kJournal));
    }
  } else {
    RefuseResults(directory, "results without a campaign.json manifest");
    created_directory_ = !Exists(directory);
    CreateDirectory(directory);
    WriteResult(manifest, ManifestJson(campaign, shard));
  }
  for (const RunRecord& r : records_) have_[r.run] = 1;
  // The journal rewritten with its complete rows only, then appended to.
  std::string journal = RunsCsvHeader(campaign);
  for (const RunRecord& r : records_) journal += RunsCsvRow(campaign, r);
  WriteResult(In(directory, kJournal), journal);
  journal_start_bytes_ = journal.size();
  journal_.open(In(directory, kJournal), std::ios::app | std::ios::binary);
  if (!journal_) throw InputError(In(directory, kJournal) + ": cannot open for appending");
}

void CampaignResults::Abandon() {
  journal_.close();
  std::error_code error;
  if (resumed_) {
    std::filesystem::resize_file(In(directory_, kJournal), journal_start_bytes_, error);
    return;
  }
  std::filesystem::remove(In(directory_, kJournal), error);
  std::filesystem::remove(In(directory_, kManifest), error);
  if (created_directory_) std::filesystem::remove(directory_, error);  // only if empty
}

void CampaignResults::ReadJournal(const std::string& path) {
  for (RunRecord& r : ReadRunsTable(campaign_, path, true)) {
    if (have_[r.run]) throw InputError(path + ": run " + std::to_string(r.run) + " appears twice");
    if (!shard_.Holds(campaign_.Key(r.run).sample)) {
      throw InputError(path + ": run " + std::to_string(r.run) + " is not in shard " + std::to_string(shard_.index) +
                       "/" + std::to_string(shard_.count));
    }
    have_[r.run] = 1;
    records_.push_back(std::move(r));
  }
}

std::vector<std::int64_t> CampaignResults::Remaining() const {
  std::vector<std::int64_t> runs;
  for (std::int64_t r = 0; r < campaign_.runs(); ++r) {
    if (!have_[r] && shard_.Holds(campaign_.Key(r).sample)) runs.push_back(r);
  }
  return runs;
}

void CampaignResults::Add(const RunRecord& record) {
  if (have_[record.run]) throw std::logic_error("CampaignResults::Add: run flown twice");
  journal_ << RunsCsvRow(campaign_, record);
  journal_.flush();
  if (!journal_) throw InputError(In(directory_, kJournal) + ": write failed (disk full?)");
  have_[record.run] = 1;
  records_.push_back(record);
}

void CampaignResults::Commit() {
  if (!Remaining().empty()) throw std::logic_error("CampaignResults::Commit: runs remain");
  std::sort(records_.begin(), records_.end(), [](const RunRecord& a, const RunRecord& b) { return a.run < b.run; });
  journal_.close();
  WriteRunsAndSummary(campaign_, directory_, records_, shard_.whole());
  std::remove(In(directory_, kJournal).c_str());
}

void MergeCampaignResults(const Campaign& campaign, const std::vector<std::string>& shard_directories,
                          const std::string& directory) {
  std::vector<RunRecord> records;
  std::vector<char> have(campaign.runs(), 0);
  std::vector<std::string> shard_seen;
  int count = 0;
  for (const std::string& dir : shard_directories) {
    const Json m = LoadJsonFile(In(dir, kManifest), "campaign manifest");
    const Json shard_json = m.is_object() && m.contains("shard") ? m["shard"] : Json();
    auto number = [&](const char* key) {
      const Json& v = shard_json.is_object() && shard_json.contains(key) ? shard_json[key] : Json();
      return v.is_number_integer() && v.get<long long>() >= 0 && v.get<long long>() <= kMaxShards
                 ? static_cast<int>(v.get<long long>())
                 : -1;
    };
    CampaignShard shard;
    shard.index = number("index");
    shard.count = number("count");
    if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
      throw InputError(In(dir, kManifest) + ": no valid shard {index, count}");
    }
    CheckManifest(campaign, In(dir, kManifest), shard);
    if (count == 0) {
      count = shard.count;
      shard_seen.assign(count, "");
    }
    if (shard.count != count) {
      throw InputError(In(dir, kManifest) + ": shard of " + std::to_string(shard.count) + ", the others of " +
                       std::to_string(count));
    }
    if (!shard_seen[shard.index].empty()) {
      throw InputError(dir + ": shard " + std::to_string(shard.index) + " given twice (also " +
                       shard_seen[shard.index] + ")");
    }
    shard_seen[shard.index] = dir;
    if (!Exists(In(dir, kRuns)) || Exists(In(dir, kJournal))) {
      throw InputError(dir + ": shard " + std::to_string(shard.index) + " is not complete (no " + kRuns +
                       "; continue it with --resume)");
    }
    for (RunRecord& r : ReadRunsTable(campaign, In(dir, kRuns), false)) {
      if (have[r.run] || !shard.Holds(campaign.Key(r.run).sample)) {
        throw InputError(In(dir, kRuns) + ": run " + std::to_string(r.run) + " repeated or not of shard " +
                         std::to_string(shard.index));
      }
      have[r.run] = 1;
      records.push_back(std::move(r));
    }
  }
  for (int k = 0; k < count; ++k) {
    if (shard_seen[k].empty()) {
      throw InputError("campaign-merge: shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");
    }
  }
  if (static_cast<std::int64_t>(records.size()) != campaign.runs()) {
    throw InputError("campaign-merge: the shards hold " + std::to_string(records.size()) + " of " +
                     std::to_string(campaign.runs()) + " runs");
  }
  RefuseResults(directory, "already holds campaign results");
  CreateDirectory(directory);
  std::sort(records.begin(), records.end(), [](const RunRecord& a, const RunRecord& b) { return a.run < b.run; });
  WriteResult(In(directory, kManifest), ManifestJson(campaign, CampaignShard{}));
  WriteRunsAndSummary(campaign, directory, records, true);
}

}  // namespace heli
