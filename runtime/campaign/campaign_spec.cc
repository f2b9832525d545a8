#include "runtime/campaign/campaign_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "runtime/campaign/campaign_metrics.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/yaml_input.h"
#include "runtime/io/yaml_options.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/scenario_options.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace {

// Values of one grid or choice, at most.
constexpr std::int64_t kMaxListValues = 1000000;
// A seed law gives integers in [0, 2^31 - 1]: the scenario's seeds are 31-bit.
constexpr int kMaxSeed = std::numeric_limits<std::int32_t>::max();
// Latin hypercube strata held (4 bytes each), at most.
constexpr double kMaxLatinHypercubeStrata = 2.5e7;

// The YAML text of a node, in flow style: what `--set KEY=TEXT` would have given.
std::string FlowText(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// True when every text reads as a finite number (then `numbers` holds them).
bool AllNumbers(const std::vector<std::string>& texts, std::vector<double>* numbers) {
  numbers->clear();
  for (const std::string& t : texts) {
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v)) return false;
    numbers->push_back(v);
  }
  return true;
}

// Values of a choice or grid from a YAML list; numbers are the values, or their indices.
void ReadValueList(const std::string& path, const YAML::Node& node, const std::string& key, Distribution* d) {
  if (!node.IsSequence() || node.size() == 0) ThrowYamlError(path, node, key, "expected a non-empty list of values");
  if (static_cast<std::int64_t>(node.size()) > kMaxListValues) {
    ThrowYamlError(path, node, key, "at most " + std::to_string(kMaxListValues) + " values");
  }
  for (const auto& v : node) d->values.push_back(FlowText(v));
  if (!AllNumbers(d->values, &d->numbers)) {
    d->numbers.clear();
    for (size_t i = 0; i < d->values.size(); ++i) d->numbers.push_back(static_cast<double>(i));
  }
}

// A grid from: to: step:.
void ReadGridRange(const std::string& path, const YAML::Node& e, const std::string& key, Distribution* d) {
  const double from = ReadFiniteDouble(path, RequireKey(path, e, key, "from"), key + ".from");
  const double to = ReadFiniteDouble(path, RequireKey(path, e, key, "to"), key + ".to");
  const double step = ReadFiniteDouble(path, RequireKey(path, e, key, "step"), key + ".step");
  *d = MakeGrid(from, to, step, YamlLocation(path, e) + ": " + key);
}

// The laws' fields, declared once: the dispersion entry's `key` and `distribution` are
// read by the loader (kCustom), each law's own fields through its table.
OptionField KeyField() { return Custom("key", "", "text", "the scenario key, by its --set path").Required(); }
OptionField LawField() {
  return Custom("distribution", "", "`uniform`, `normal`, `lognormal`, `choice`, `grid`, `seed`, `direction`",
                "the law")
      .Required();
}

const OptionTable& UniformTable() {
  using O = Distribution;
  static const OptionTable table = OptionTable::Of<O>(
      "uniform", {KeyField(), LawField(), Number(&O::min, "min", "key's", AnyFinite(), "lower end").Required(),
                  Number(&O::max, "max", "key's", AnyFinite(), "upper end").Required()});
  return table;
}

const OptionTable& NormalTable() {
  using O = Distribution;
  static const OptionTable table = OptionTable::Of<O>(
      "normal",
      {KeyField(), LawField(), Number(&O::mean, "mean", "key's", AnyFinite(), "mean").Required(),
       Number(&O::standard_deviation, "standard_deviation", "key's", AnyFinite(), "standard deviation").Required(),
       Number(&O::min, "min", "key's", AnyFinite(), "truncation, lower (default: none)"),
       Number(&O::max, "max", "key's", AnyFinite(), "truncation, upper (default: none)")});
  return table;
}

const OptionTable& LognormalTable() {
  using O = Distribution;
  Distribution defaults;
  defaults.min = 0.0;
  static const OptionTable table = OptionTable::WithFileDefaults<O>(
      "lognormal", defaults,
      {KeyField(), LawField(), Number(&O::median, "median", "key's", AnyFinite(), "median").Required(),
       Number(&O::log_sigma, "sigma", "", AnyFinite(), "standard deviation of ln X").Required(),
       Number(&O::min, "min", "key's", AnyFinite(), "truncation, lower"),
       Number(&O::max, "max", "key's", AnyFinite(), "truncation, upper (default: none)")});
  return table;
}

const OptionTable& ChoiceTable() {
  static const OptionTable table = OptionTable::Of<Distribution>(
      "choice", {KeyField(), LawField(),
                 Custom("values", "", "list", "the values (numbers, or any YAML: a preset name...)").Required(),
                 Custom("weights", "", "list of numbers", "their weights (default: equal)")});
  return table;
}

const OptionTable& GridTable() {
  static const OptionTable table = OptionTable::Of<Distribution>(
      "grid", {KeyField(), LawField(), Custom("values", "", "list", "the grid's values, or ..."),
               Custom("from", "key's", "number", "... from, to and step"), Custom("to", "key's", "number", ""),
               Custom("step", "key's", "number", "")});
  return table;
}

const OptionTable& SeedTable() {
  static const OptionTable table = OptionTable::Of<Distribution>("seed", {KeyField(), LawField()});
  return table;
}

const OptionTable& DirectionTable() {
  static const OptionTable table =
      OptionTable::Of<Distribution>("direction", {KeyField(), LawField(),
                                                  Custom("plane", "", "`sphere`, `horizontal`",
                                                         "unit vectors on the sphere (default) or in the "
                                                         "horizontal plane")});
  return table;
}

}  // namespace

const OptionTable& DispersionTable(Distribution::Kind kind) {
  switch (kind) {
    case Distribution::Kind::kUniform: return UniformTable();
    case Distribution::Kind::kNormal: return NormalTable();
    case Distribution::Kind::kLognormal: return LognormalTable();
    case Distribution::Kind::kChoice: return ChoiceTable();
    case Distribution::Kind::kGrid: return GridTable();
    case Distribution::Kind::kSeed: return SeedTable();
    case Distribution::Kind::kDirection: return DirectionTable();
  }
  return UniformTable();
}

const OptionTable& CampaignControllerTable() {
  using O = CampaignController;
  static const OptionTable table =
      OptionTable::Of<O>("campaign controller",
                         {Text(&O::name, "name", "a controller of the registry (pid, backstepping, ...)").Required(),
                          Text(&O::label, "label", "the name its rows carry (default: name)"),
                          Custom("set", "", "map of scenario key: value",
                                 "overrides of this controller's runs, after the campaign's set")});
  return table;
}

std::vector<OptionDocSection> CampaignOptionDocSections() {
  return {{"docs/campaigns.md", "campaign", "", &CampaignOptionTable(), false},
          {"docs/campaigns.md", "campaign.controller", "", &CampaignControllerTable()}};
}

const OptionTable& CampaignOptionTable() {
  using O = CampaignSpec;
  static const OptionTable table = OptionTable::Of<O>(
      "campaign",
      {
          Text(&O::name, "name", "the campaign's name").Required(),
          Text(&O::description, "description", "what it studies"),
          Custom("scenario", "", "text", "one scenario file (relative to the campaign), or ..."),
          Custom("scenarios", "", "list", "... a list of them"),
          Custom("controllers", "", "list",
                 "controller names, or {name, label, set} each (default: the first "
                 "scenario's controller)"),
          Integer(&O::samples, "samples", Between(1, static_cast<double>(kMaxCampaignRuns)),
                  "random draws per grid point")
              .Required(),
          Integer(&O::seed, "seed", Between(0, kMaxSeed),
                  "the campaign's seed (each run's values depend on it and "
                  "the run's index only)")
              .Required(),
          Custom("sampling", "", "`random`, `latin_hypercube`", "how the uniforms of the draws are sampled"),
          Custom("set", "", "map of scenario key: value", "fixed overrides of every run, before the dispersions"),
          Custom("dispersions", "", "list", "a law per scenario key (below)"),
          Custom("failure", "", "map of metric: limit",
                 "a run fails when it diverges or a metric exceeds its "
                 "limit"),
      });
  return table;
}

namespace {

// One entry of `dispersions:`: {key, distribution, and the law's fields}.
CampaignDispersion LoadDispersion(const std::string& path, const YAML::Node& e, const std::string& key) {
  CampaignDispersion out;
  out.location = YamlLocation(path, e);
  if (!e.IsMap()) ThrowYamlError(path, e, key, "expected a map {key, distribution, ...}");
  out.key = ReadString(path, RequireKey(path, e, key, "key"), key + ".key");
  if (out.key.empty() || out.key.find('=') != std::string::npos) {
    ThrowYamlError(path, e["key"], key + ".key", "expected a dotted scenario key, e.g. wind.gust.magnitude");
  }
  const YAML::Node law = RequireKey(path, e, key, "distribution");
  const std::string name = ReadString(path, law, key + ".distribution");
  Distribution& d = out.distribution;
  const std::vector<std::pair<std::string, Distribution::Kind>> kinds = {
      {"uniform", Distribution::Kind::kUniform},     {"normal", Distribution::Kind::kNormal},
      {"lognormal", Distribution::Kind::kLognormal}, {"choice", Distribution::Kind::kChoice},
      {"grid", Distribution::Kind::kGrid},           {"seed", Distribution::Kind::kSeed},
      {"direction", Distribution::Kind::kDirection}};
  bool known = false;
  for (const auto& [kind_name, kind] : kinds) {
    if (kind_name == name) {
      d.kind = kind;
      known = true;
    }
  }
  if (!known) {
    ThrowYamlError(path, law, key + ".distribution",
                   "'" + name + "' is not one of: uniform, normal, lognormal, choice, grid, seed, direction");
  }
  const OptionTable& table = DispersionTable(d.kind);
  const Distribution::Kind kind = d.kind;
  d = table.FileDefaults<Distribution>();
  d.kind = kind;
  ReadOptions(path, e, key, table, &d);
  if (d.kind == Distribution::Kind::kChoice) {
    ReadValueList(path, RequireKey(path, e, key, "values"), key + ".values", &d);
    if (e["weights"]) {
      d.weights = ReadDoubleList(path, e["weights"], key + ".weights", static_cast<int>(d.values.size()));
    } else {
      d.weights.assign(d.values.size(), 1.0);
    }
  } else if (d.kind == Distribution::Kind::kGrid) {
    if (e["values"] && (e["from"] || e["to"] || e["step"])) {
      ThrowYamlError(path, e, key, "give a grid's values or from/to/step, not both");
    }
    if (e["values"]) {
      ReadValueList(path, e["values"], key + ".values", &d);
    } else {
      ReadGridRange(path, e, key, &d);
    }
  } else if (d.kind == Distribution::Kind::kDirection) {
    const std::string plane = e["plane"] ? ReadString(path, e["plane"], key + ".plane") : "sphere";
    if (plane != "horizontal" && plane != "sphere") {
      ThrowYamlError(path, e["plane"], key + ".plane", "'" + plane + "' is not one of: horizontal, sphere");
    }
    d.horizontal = plane == "horizontal";
  }
  CheckDistribution(d, out.location, key);
  if (d.kind == Distribution::Kind::kChoice) {
    double total = 0.0;
    for (const double w : d.weights) total += w;
    for (double& w : d.weights) w /= total;
  }
  return out;
}

std::vector<CampaignController> LoadControllers(const std::string& path, const YAML::Node& node) {
  if (!node.IsSequence() || node.size() == 0) {
    ThrowYamlError(path, node, "controllers", "expected a non-empty list of controller names");
  }
  std::vector<std::string> known;
  for (const ControllerEntry& e : ControllerCatalog()) known.push_back(e.name);
  std::vector<CampaignController> controllers;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string key = "controllers[" + std::to_string(i) + "]";
    CampaignController c;
    const YAML::Node item = node[i];
    if (item.IsScalar()) {
      c.name = ReadString(path, item, key);
    } else {
      ReadOptions(path, item, key, CampaignControllerTable(), &c);
      if (item["set"]) {
        const YAML::Node set = item["set"];
        if (!set.IsMap()) ThrowYamlError(path, set, key + ".set", "expected a map of scenario key: value");
        for (const auto& kv : set)
          c.overrides.push_back(KeyName(path, kv.first, key + ".set") + "=" + FlowText(kv.second));
      }
    }
    if (c.label.empty()) c.label = c.name;
    bool found = false;
    for (const std::string& k : known) found = found || k == c.name;
    if (!found) ThrowYamlError(path, item, key, "'" + c.name + "' is not a controller (" + JoinNames(known) + ")");
    for (const CampaignController& other : controllers) {
      if (other.label == c.label) ThrowYamlError(path, item, key, "label '" + c.label + "' given twice");
    }
    controllers.push_back(c);
  }
  return controllers;
}

std::vector<FailureCriterion> LoadFailure(const std::string& path, const YAML::Node& node) {
  if (!node.IsMap()) ThrowYamlError(path, node, "failure", "expected a map of metric: limit");
  std::vector<FailureCriterion> criteria;
  for (const auto& kv : node) {
    const std::string metric = KeyName(path, kv.first, "failure");
    if (FindCampaignMetric(metric) < 0) {
      ThrowYamlError(path, kv.first, "failure." + metric,
                     "not a metric (metrics: " + JoinNames(CampaignMetricNames()) + ")");
    }
    criteria.push_back({metric, ReadFiniteDouble(path, kv.second, "failure." + metric)});
  }
  return criteria;
}

void LoadScenarioList(const std::string& path, const YAML::Node& root, CampaignSpec* spec) {
  if (root["scenario"] && root["scenarios"]) ThrowYamlError(path, root, "scenarios", "give scenario or scenarios");
  std::vector<std::string> names;
  if (root["scenario"]) {
    names.push_back(ReadString(path, root["scenario"], "scenario"));
  } else {
    const YAML::Node list = RequireKey(path, root, "", "scenarios");
    if (!list.IsSequence() || list.size() == 0) {
      ThrowYamlError(path, list, "scenarios", "expected a non-empty list of scenario files");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      names.push_back(ReadString(path, list[i], "scenarios[" + std::to_string(i) + "]"));
    }
  }
  for (const std::string& n : names) {
    spec->scenarios_as_written.push_back(n);
    spec->scenarios.push_back(ResolveRelativeTo(path, n));
  }
}

}  // namespace

CampaignSpec LoadCampaignSpec(const std::string& path) {
  const YamlDocument doc = LoadYamlFile(path);
  const YAML::Node& root = doc.root;
  CampaignSpec spec;
  spec.path = path;
  ReadOptions(path, root, "", CampaignOptionTable(), &spec);
  LoadScenarioList(path, root, &spec);
  if (root["controllers"]) spec.controllers = LoadControllers(path, root["controllers"]);
  if (root["sampling"]) {
    const std::string s = ReadString(path, root["sampling"], "sampling");
    if (s != "random" && s != "latin_hypercube") {
      ThrowYamlError(path, root["sampling"], "sampling", "'" + s + "' is not one of: random, latin_hypercube");
    }
    spec.latin_hypercube = s == "latin_hypercube";
  }
  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) ThrowYamlError(path, set, "set", "expected a map of scenario key: value");
    for (const auto& kv : set) spec.overrides.push_back(KeyName(path, kv.first, "set") + "=" + FlowText(kv.second));
  }
  if (const YAML::Node list = root["dispersions"]) {
    if (!list.IsSequence()) ThrowYamlError(path, list, "dispersions", "expected a list of dispersions");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = "dispersions[" + std::to_string(i) + "]";
      CampaignDispersion d = LoadDispersion(path, list[i], key);
      for (const CampaignDispersion& other : spec.dispersions) {
        if (other.key == d.key) ThrowYamlError(path, list[i]["key"], key + ".key", "'" + d.key + "' dispersed twice");
      }
      spec.dispersions.push_back(d);
    }
  }
  if (root["failure"]) spec.failure = LoadFailure(path, root["failure"]);
  CheckCampaignSize(spec, YamlLocation(path, root["samples"]) + ": samples");
  return spec;
}

CampaignSpec LoadCampaignSpec(const std::string& path, std::optional<std::int64_t> samples,
                              const std::vector<std::string>& overrides) {
  CampaignSpec spec = LoadCampaignSpec(path);
  if (samples) {
    if (*samples < 1 || *samples > kMaxCampaignRuns) {
      throw InputError("--samples " + std::to_string(*samples) + ": expected 1 .. " + std::to_string(kMaxCampaignRuns) +
                       " samples");
    }
    spec.samples = *samples;
    CheckCampaignSize(spec, "--samples " + std::to_string(*samples));
  }
  spec.overrides.insert(spec.overrides.end(), overrides.begin(), overrides.end());
  return spec;
}

namespace {

// The smallest and largest values a law can draw (each component for a direction).
std::pair<double, double> Support(const Distribution& d) {
  switch (d.kind) {
    case Distribution::Kind::kUniform:
    case Distribution::Kind::kNormal:
    case Distribution::Kind::kLognormal: return {d.min, d.max};
    case Distribution::Kind::kChoice:
    case Distribution::Kind::kGrid: {
      const auto [lo, hi] = std::minmax_element(d.numbers.begin(), d.numbers.end());
      return {*lo, *hi};
    }
    case Distribution::Kind::kSeed: return {0.0, static_cast<double>(kMaxSeed)};
    case Distribution::Kind::kDirection: return {-1.0, 1.0};
  }
  return {0.0, 0.0};
}

// True when the law's values are numbers (a choice of names is checked by the loader).
bool DrawsNumbers(const Distribution& d) {
  if (d.kind != Distribution::Kind::kChoice && d.kind != Distribution::Kind::kGrid) return true;
  std::vector<double> numbers;
  return AllNumbers(d.values, &numbers);
}

}  // namespace

void CheckDispersionRanges(const CampaignSpec& spec, const std::string& scenario_path, const YAML::Node& root) {
  for (size_t k = 0; k < spec.dispersions.size(); ++k) {
    const CampaignDispersion& dispersion = spec.dispersions[k];
    const OptionField* field = FindScenarioOption(root, dispersion.key);
    if (field == nullptr || !DrawsNumbers(dispersion.distribution)) continue;
    const OptionField::Kind kind = field->kind();
    if (kind != OptionField::Kind::kNumber && kind != OptionField::Kind::kInteger &&
        kind != OptionField::Kind::kVector) {
      continue;
    }
    const OptionRange range = field->range().InFiles();
    const auto [lo, hi] = Support(dispersion.distribution);
    if (range.Contains(lo) && range.Contains(hi)) continue;
    const std::string law = dispersion.distribution.kind == Distribution::Kind::kNormal      ? "normal"
                            : dispersion.distribution.kind == Distribution::Kind::kLognormal ? "lognormal"
                                                                                             : "law";
    const double bad = range.Contains(lo) ? hi : lo;
    const std::string declared = range.Describe() + (field->unit().empty() ? "" : " " + field->unit());
    const std::string problem = std::isfinite(bad)
                                    ? range.Violation(bad, FormatDouble(bad)) + " (the " + law + "'s " +
                                          (bad == lo ? "lower" : "upper") +
                                          " end; give min and max inside the key's range " + declared + ")"
                                    : "an unbounded " + law + " can draw values outside the key's range " + declared +
                                          ": give min and max inside it";
    throw InputError(dispersion.location + ": dispersions[" + std::to_string(k) + "]: scenario " + scenario_path +
                     ": " + dispersion.key + ": " + problem);
  }
}

void CheckCampaignSize(const CampaignSpec& spec, const std::string& where) {
  double runs = static_cast<double>(spec.samples) * static_cast<double>(spec.scenarios.size()) *
                static_cast<double>(std::max<size_t>(1, spec.controllers.size()));
  double uniforms = 0.0;
  for (const CampaignDispersion& d : spec.dispersions) {
    if (d.distribution.kind == Distribution::Kind::kGrid) runs *= static_cast<double>(d.distribution.values.size());
    uniforms += UniformsPerDraw(d.distribution);
  }
  if (runs > static_cast<double>(kMaxCampaignRuns)) {
    throw InputError(where + ": the campaign has " + FormatNumber(runs, 6) +
                     " runs (samples x grid points x scenarios x controllers); at most " +
                     std::to_string(kMaxCampaignRuns));
  }
  if (spec.latin_hypercube && uniforms * static_cast<double>(spec.samples) > kMaxLatinHypercubeStrata) {
    throw InputError(where + ": latin_hypercube holds samples x dispersed numbers = " +
                     FormatNumber(uniforms * static_cast<double>(spec.samples), 6) + " strata; at most " +
                     FormatNumber(kMaxLatinHypercubeStrata, 6) + " (fewer samples, or random sampling)");
  }
}

Distribution MakeGrid(double from, double to, double step, const std::string& where) {
  if (!(step > 0.0) || !(to >= from) || !std::isfinite(from) || !std::isfinite(to)) {
    throw InputError(where + ": a grid needs from <= to and step > 0, got from " + FormatNumber(from) + ", to " +
                     FormatNumber(to) + ", step " + FormatNumber(step));
  }
  const double count = std::floor((to - from) / step + 1e-9) + 1.0;
  if (!(count <= static_cast<double>(kMaxListValues))) {
    throw InputError(where + ": the grid has " + FormatNumber(count) + " values; at most " +
                     std::to_string(kMaxListValues));
  }
  Distribution d;
  d.kind = Distribution::Kind::kGrid;
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(count); ++i) {
    const double v = from + static_cast<double>(i) * step;
    d.values.push_back(FormatDouble(v));
    d.numbers.push_back(v);
  }
  return d;
}

CampaignSampler::CampaignSampler(const CampaignSpec& spec) : spec_(spec) {
  for (const CampaignDispersion& d : spec.dispersions) {
    if (d.distribution.kind == Distribution::Kind::kGrid) {
      grid_points_ *= static_cast<std::int64_t>(d.distribution.values.size());
    }
  }
  if (spec.latin_hypercube) {
    for (size_t k = 0; k < spec.dispersions.size(); ++k) {
      for (int j = 0; j < UniformsPerDraw(spec.dispersions[k].distribution); ++j) {
        strata_.push_back(LatinHypercubeStrata(spec.seed, 8 * k + j, static_cast<std::uint32_t>(spec.samples)));
      }
    }
  }
}

std::vector<DispersedValue> CampaignSampler::Values(std::int64_t sample) const {
  const std::uint64_t replicate = static_cast<std::uint64_t>(sample % spec_.samples);
  std::int64_t grid_rest = sample / spec_.samples;  // mixed radix, the last grid the fastest
  std::vector<DispersedValue> values(spec_.dispersions.size());
  for (size_t k = spec_.dispersions.size(); k-- > 0;) {
    const Distribution& d = spec_.dispersions[k].distribution;
    if (d.kind != Distribution::Kind::kGrid) continue;
    const std::int64_t size = static_cast<std::int64_t>(d.values.size());
    const std::int64_t index = grid_rest % size;
    grid_rest /= size;
    values[k] = {d.values[index], {d.numbers[index]}};
  }
  size_t stratum = 0;
  for (size_t k = 0; k < spec_.dispersions.size(); ++k) {
    const Distribution& d = spec_.dispersions[k].distribution;
    if (d.kind == Distribution::Kind::kGrid) continue;
    if (d.kind == Distribution::Kind::kSeed) {
      const std::uint64_t seed = CounterHash(spec_.seed, replicate, k, 0) >> 33;  // [0, 2^31 - 1]
      values[k] = {std::to_string(seed), {static_cast<double>(seed)}};
      continue;
    }
    double u[2];
    for (int j = 0; j < UniformsPerDraw(d); ++j) {
      const double jitter = UnitInterval(CounterHash(spec_.seed, replicate, k, j));
      u[j] = strata_.empty()
                 ? jitter
                 : (static_cast<double>(strata_[stratum++][replicate]) + jitter) / static_cast<double>(spec_.samples);
    }
    values[k].components = DrawFromUniforms(d, u, &values[k].text);
  }
  return values;
}

}  // namespace heli
