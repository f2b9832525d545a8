#include "runtime/campaign/campaign.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "runtime/campaign/campaign_metrics.h"
#include "runtime/common/errors.h"
#include "runtime/common/parallel_for.h"
#include "runtime/common/text.h"
#include "runtime/io/json_text.h"
#include "runtime/io/yaml_input.h"
#include "runtime/io/yaml_overrides.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace {

// Values of a choice or grid loaded one by one when the campaign is checked, at most
// (beyond that: the first, the last, the smallest and the largest).
constexpr size_t kMaxProbedValues = 50;

// The values of dispersion `d` that the check loads the scenarios with: the ends of its
// support, every listed value (or the extreme ones of a long list).
std::vector<DispersedValue> ProbeValues(const Distribution& d) {
  auto number = [](double v) { return DispersedValue{FormatDouble(v), {v}}; };
  std::vector<DispersedValue> probes;
  switch (d.kind) {
    case Distribution::Kind::kUniform: return {number(d.min), number(d.max)};
    case Distribution::Kind::kNormal:
    case Distribution::Kind::kLognormal: {
      const double centre = d.kind == Distribution::Kind::kNormal ? d.mean : d.median;
      probes.push_back(number(std::isfinite(d.min) && d.min > -1e300 ? d.min : centre));
      probes.push_back(number(std::isfinite(d.max) ? d.max : centre));
      if (d.kind == Distribution::Kind::kLognormal && !(d.min > 0.0)) probes.front() = number(centre);
      return probes;
    }
    case Distribution::Kind::kChoice:
    case Distribution::Kind::kGrid: {
      std::vector<size_t> picks;
      if (d.values.size() <= kMaxProbedValues) {
        for (size_t i = 0; i < d.values.size(); ++i) picks.push_back(i);
      } else {
        const auto [lo, hi] = std::minmax_element(d.numbers.begin(), d.numbers.end());
        picks = {0, d.values.size() - 1, static_cast<size_t>(lo - d.numbers.begin()),
                 static_cast<size_t>(hi - d.numbers.begin())};
      }
      for (const size_t i : picks) probes.push_back({d.values[i], {d.numbers[i]}});
      return probes;
    }
    case Distribution::Kind::kSeed:
      return {{"0", {0.0}}, {std::to_string(std::numeric_limits<std::int32_t>::max()), {0.0}}};
    case Distribution::Kind::kDirection: return {{"[1, 0, 0]", {1, 0, 0}}, {"[0, 0, 1]", {0, 0, 1}}};
  }
  return probes;
}

const char* DistributionName(Distribution::Kind kind) {
  switch (kind) {
    case Distribution::Kind::kUniform: return "uniform";
    case Distribution::Kind::kNormal: return "normal";
    case Distribution::Kind::kLognormal: return "lognormal";
    case Distribution::Kind::kChoice: return "choice";
    case Distribution::Kind::kGrid: return "grid";
    case Distribution::Kind::kSeed: return "seed";
    case Distribution::Kind::kDirection: return "direction";
  }
  return "?";
}

// The specification as canonical JSON: what the results depend on, without paths on this
// machine (scenario files as written in the campaign file; descriptions left out).
std::string CanonicalSpec(const CampaignSpec& spec) {
  using Json = nlohmann::ordered_json;
  Json out;
  out["name"] = spec.name;
  out["scenarios"] = spec.scenarios_as_written;
  Json controllers = Json::array();
  for (const CampaignController& c : spec.controllers) {
    controllers.push_back({{"name", c.name}, {"label", c.label}, {"set", c.overrides}});
  }
  out["controllers"] = controllers;
  out["samples"] = spec.samples;
  out["seed"] = spec.seed;
  out["sampling"] = spec.latin_hypercube ? "latin_hypercube" : "random";
  out["set"] = spec.overrides;
  Json dispersions = Json::array();
  for (const CampaignDispersion& d : spec.dispersions) {
    const Distribution& law = d.distribution;
    Json j = {{"key", d.key}, {"distribution", DistributionName(law.kind)}};
    auto bound = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
    switch (law.kind) {
      case Distribution::Kind::kUniform: j["min"] = law.min, j["max"] = law.max; break;
      case Distribution::Kind::kNormal:
        j["mean"] = law.mean, j["standard_deviation"] = law.standard_deviation;
        j["min"] = bound(law.min), j["max"] = bound(law.max);
        break;
      case Distribution::Kind::kLognormal:
        j["median"] = law.median, j["sigma"] = law.log_sigma, j["min"] = law.min, j["max"] = bound(law.max);
        break;
      case Distribution::Kind::kChoice: j["values"] = law.values, j["weights"] = law.weights; break;
      case Distribution::Kind::kGrid: j["values"] = law.values; break;
      case Distribution::Kind::kSeed: break;
      case Distribution::Kind::kDirection: j["plane"] = law.horizontal ? "horizontal" : "sphere"; break;
    }
    dispersions.push_back(j);
  }
  out["dispersions"] = dispersions;
  Json failure = Json::object();
  for (const FailureCriterion& c : spec.failure) failure[c.metric] = c.limit;
  out["failure"] = failure;
  return JsonText(out);
}

// Which part of the campaign an override comes from, for messages.
std::string OverrideOrigin(const CampaignSpec& spec, const std::string& override_text) {
  for (size_t k = 0; k < spec.dispersions.size(); ++k) {
    const std::string prefix = spec.dispersions[k].key + "=";
    if (override_text.compare(0, prefix.size(), prefix) == 0) {
      return spec.dispersions[k].location + ": dispersions[" + std::to_string(k) + "]";
    }
  }
  for (const CampaignController& c : spec.controllers) {
    for (const std::string& o : c.overrides) {
      if (o == override_text) return spec.path + ": controllers (" + c.label + ").set";
    }
  }
  return spec.path + ": set";
}

// The message of a scenario error, after the campaign's entry behind it.  When the error
// is at a key, the override for that very key is blamed before one that only contains it
// ("wind.gust.magnitud=3" before "wind.gust={...}", which the scenario loader names first).
std::string ScenarioErrorMessage(const CampaignSpec& spec, const std::string& scenario,
                                 const std::vector<std::string>& overrides, const InputError& e) {
  const std::string what = e.what();
  const std::string& key = e.key_path();
  if (!key.empty() && e.location().compare(0, 6, "--set ") == 0) {
    const std::string* best = nullptr;
    size_t best_length = 0;
    for (const std::string& o : overrides) {
      const std::string o_key = o.substr(0, o.find('='));
      const bool exact = o_key == key;
      const bool contains = key.compare(0, o_key.size(), o_key) == 0 && key.size() > o_key.size() &&
                            (key[o_key.size()] == '.' || key[o_key.size()] == '[');
      const size_t length = exact ? std::string::npos : contains ? o_key.size() : 0;
      if (length > 0 && length >= best_length) best = &o, best_length = length;  // the later one applies
    }
    if (best != nullptr) {
      return OverrideOrigin(spec, *best) + ": scenario " + scenario + ": --set " + *best + ": " + key + ": " +
             e.detail();
    }
  }
  if (what.compare(0, 6, "--set ") == 0) {
    for (const std::string& o : overrides) {
      if (what.compare(6, o.size(), o) == 0 && (what.size() == 6 + o.size() || what[6 + o.size()] == ':')) {
        return OverrideOrigin(spec, o) + ": scenario " + scenario + ": " + what;
      }
    }
  }
  return spec.path + ": scenario " + scenario + ": " + what;
}

}  // namespace

Campaign::Campaign(CampaignSpec spec)
    : spec_(std::move(spec)),
      sampler_(std::make_unique<CampaignSampler>(spec_)),
      cache_(std::make_unique<YamlFileCache>()) {
  for (size_t k = 0; k < spec_.dispersions.size(); ++k) {
    const CampaignDispersion& d = spec_.dispersions[k];
    const bool influence = d.distribution.kind != Distribution::Kind::kSeed;
    if (d.distribution.kind == Distribution::Kind::kDirection) {
      for (int c = 0; c < 3; ++c) value_columns_.push_back({d.key + "." + std::to_string(c), int(k), c, influence});
    } else {
      value_columns_.push_back({d.key, static_cast<int>(k), 0, influence});
    }
  }
  CheckAgainstScenarios();
  canonical_spec_ = CanonicalSpec(spec_);
  std::string fingerprinted = canonical_spec_;
  for (const auto& [path, hash] : cache_->Files()) fingerprinted += "\n" + std::to_string(hash);
  fingerprint_ = Fnv1a64(fingerprinted);
}

Campaign::RunKey Campaign::Key(std::int64_t run) const {
  RunKey key;
  key.controller = static_cast<int>(run % controllers());
  const std::int64_t rest = run / controllers();
  key.scenario = static_cast<int>(rest % scenarios());
  key.sample = rest / scenarios();
  return key;
}

std::vector<std::string> Campaign::Overrides(std::int64_t run) const {
  const RunKey key = Key(run);
  std::vector<std::string> overrides = spec_.overrides;
  const CampaignController& c = spec_.controllers[key.controller];
  overrides.insert(overrides.end(), c.overrides.begin(), c.overrides.end());
  const std::vector<DispersedValue> values = sampler_->Values(key.sample);
  for (size_t k = 0; k < values.size(); ++k) overrides.push_back(DispersionOverride(spec_.dispersions[k], values[k]));
  return overrides;
}

std::string Campaign::Describe(std::int64_t run) const {
  const RunKey key = Key(run);
  std::string values;
  const std::vector<DispersedValue> v = sampler_->Values(key.sample);
  for (size_t k = 0; k < v.size(); ++k) values += (k ? ", " : "") + spec_.dispersions[k].key + "=" + v[k].text;
  return "run " + std::to_string(run) + " (sample " + std::to_string(key.sample) + (values.empty() ? "" : ": ") +
         values + "; scenario " + scenario_names_[key.scenario] + ", controller " +
         spec_.controllers[key.controller].label + ")";
}

Scenario Campaign::LoadRunScenario(std::int64_t run) const {
  const RunKey key = Key(run);
  const std::string& path = spec_.scenarios[key.scenario];
  const std::vector<std::string> overrides = Overrides(run);
  try {
    const YamlFileCache::Scope cached(cache_.get());
    return LoadScenario(path, overrides);
  } catch (const InputError&) {
    // Again from the files, for the message with the file's line.
    try {
      const YamlFileCache::Scope direct(nullptr);
      LoadScenario(path, overrides);
    } catch (const InputError& e) {
      throw InputError(spec_.path + ": " + Describe(run) + ": " + e.what());
    }
    throw;
  }
}

Campaign::~Campaign() = default;

std::vector<std::pair<std::string, std::uint64_t>> Campaign::files() const { return cache_->Files(); }

void Campaign::CheckAgainstScenarios() {
  const YamlFileCache::Scope cached(cache_.get());
  const std::vector<DispersedValue> sample0 = sampler_->Values(0);
  // Loads scenario `s` with the campaign's overrides, `extra` and the values `values`.
  auto load = [&](size_t s, const std::vector<std::string>& extra, const std::vector<DispersedValue>& values) {
    std::vector<std::string> overrides = spec_.overrides;
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    for (size_t k = 0; k < values.size(); ++k) overrides.push_back(DispersionOverride(spec_.dispersions[k], values[k]));
    try {
      try {
        return LoadScenario(spec_.scenarios[s], overrides);
      } catch (const InputError&) {
        const YamlFileCache::Scope direct(nullptr);  // for the message with the file's line
        return LoadScenario(spec_.scenarios[s], overrides);
      }
    } catch (const InputError& e) {
      throw InputError(ScenarioErrorMessage(spec_, spec_.scenarios[s], overrides, e));
    }
  };
  for (size_t s = 0; s < spec_.scenarios.size(); ++s) {
    // Every law inside its key's declared range, before anything is flown.
    YamlDocument doc = LoadYamlFile(spec_.scenarios[s]);
    for (const std::string& o : spec_.overrides) ApplyOverride(doc.root, o);
    CheckDispersionRanges(spec_, spec_.scenarios[s], doc.root);
    const Scenario scenario = load(s, {}, sample0);
    for (const std::string& other : scenario_names_) {
      if (other == scenario.name) {
        throw InputError(spec_.path + ": scenarios: two scenarios are named '" + other + "' (rows name scenarios)");
      }
    }
    scenario_names_.push_back(scenario.name);
    if (spec_.controllers.empty())
      spec_.controllers.push_back({scenario.controller_name, scenario.controller_name, {}});
  }
  for (size_t s = 0; s < spec_.scenarios.size(); ++s) {
    for (const CampaignController& c : spec_.controllers) {
      const Scenario scenario = load(s, c.overrides, sample0);
      try {
        MakeScenarioController(scenario, c.name);
      } catch (const InputError& e) {
        throw InputError(spec_.path + ": controllers (" + c.label + "): scenario " + spec_.scenarios[s] + ": " +
                         e.what());
      }
    }
    for (size_t k = 0; k < spec_.dispersions.size(); ++k) {
      for (const DispersedValue& probe : ProbeValues(spec_.dispersions[k].distribution)) {
        std::vector<DispersedValue> values = sample0;
        values[k] = probe;
        load(s, {}, values);
      }
    }
  }
}

RunRecord FlyRun(const Campaign& campaign, std::int64_t run, const std::function<void(const RunOutcome&)>& observe) {
  const Campaign::RunKey key = campaign.Key(run);
  const Scenario scenario = campaign.LoadRunScenario(run);
  std::unique_ptr<Controller> controller;
  try {
    controller = MakeScenarioController(scenario, campaign.controller(key.controller).name);
  } catch (const InputError& e) {
    throw InputError(campaign.spec().path + ": " + campaign.Describe(run) + ": " + e.what());
  }
  RunRecord record;
  record.run = run;
  std::optional<SimulationResult> result;
  try {
    result = SimulateScenario(scenario, *controller);
  } catch (const NumericalError& e) {
    record.metrics.assign(CampaignMetricNames().size(), std::numeric_limits<double>::quiet_NaN());
    record.diverged = true;
    record.divergence_time_s = std::numeric_limits<double>::quiet_NaN();
    record.cause = std::string("numerical failure: ") + e.what();
  }
  if (result) {
    record.metrics = CampaignMetrics(*result);
    record.diverged = result->diverged;
    record.divergence_time_s = result->diverged ? result->divergence_time_s : std::numeric_limits<double>::quiet_NaN();
    if (result->diverged) record.cause = result->divergence_cause;
  }
  if (observe) observe({record, &scenario, result ? &*result : nullptr});
  return record;
}

void FlyRuns(const Campaign& campaign, const std::vector<std::int64_t>& runs, int jobs,
             const std::function<void(const RunOutcome&)>& on_done) {
  std::atomic<bool> stop{false};
  std::mutex lock;
  std::exception_ptr first_error;
  ParallelFor(static_cast<int>(runs.size()), jobs, [&](int i) {
    if (stop) return;  // after an error: hand out no more runs
    try {
      const YamlFileCache::Scope cached(campaign.cache());
      FlyRun(campaign, runs[i], [&](const RunOutcome& outcome) {
        const std::lock_guard<std::mutex> guard(lock);
        if (!stop) on_done(outcome);
      });
    } catch (...) {
      const std::lock_guard<std::mutex> guard(lock);
      if (!first_error) first_error = std::current_exception();
      stop = true;
    }
  });
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace heli
