#include "runtime/controller_registry.h"

#include "runtime/backstepping_controller.h"
#include "runtime/errors.h"
#include "runtime/pid_controller.h"
#include "runtime/text.h"
#include "runtime/yaml_input.h"

namespace heli {

struct ControllerGains::Entry {
  std::string path;      // file it came from
  std::string key_path;  // its key path there
  YAML::Node node;
};

ControllerGains::ControllerGains() = default;
ControllerGains::~ControllerGains() = default;
ControllerGains::ControllerGains(const ControllerGains&) = default;
ControllerGains& ControllerGains::operator=(const ControllerGains&) = default;

bool ControllerGains::Has(const std::string& key) const { return entries_.count(key) > 0; }

namespace {

std::unique_ptr<Controller> MakePid(const ControllerGains& g, const ControllerContext& context) {
  PidGains gains;
  for (const PidGainField& field : PidGainFields()) gains.*field.member = g.Number(field.key);
  g.RejectUnused();
  return std::make_unique<PidController>(gains, context.input_limit);
}

}  // namespace

ControllerGains ControllerGains::Load(const std::string& scenario_path, const YAML::Node& node,
                                      const std::string& key_path) {
  ControllerGains gains;
  gains.where_ = scenario_path + ": " + key_path;
  if (!node.IsDefined() || node.IsNull()) return gains;
  if (!node.IsMap()) ThrowYamlError(scenario_path, node, key_path, "expected a map of gains (and optionally file:)");
  // `file:` is one gains file or a list of them, merged in order (later ones override).
  std::vector<std::string> files;
  if (const YAML::Node file = node["file"]) {
    if (file.IsSequence()) {
      for (size_t i = 0; i < file.size(); ++i) {
        files.push_back(ReadString(scenario_path, file[i], key_path + ".file[" + std::to_string(i) + "]"));
      }
    } else {
      files.push_back(ReadString(scenario_path, file, key_path + ".file"));
    }
  }
  for (const std::string& file : files) {
    const std::string path = ResolveRelativeTo(scenario_path, file);
    const YamlDocument doc = LoadYamlFile(path);
    if (!doc.root.IsMap()) ThrowYamlError(path, doc.root, "(top level)", "expected a map of gains");
    for (const auto& item : doc.root) {
      const std::string key = item.first.as<std::string>();
      gains.entries_[key] = std::make_shared<const Entry>(Entry{path, key, item.second});
    }
    gains.where_ += " (and " + path + ")";
  }
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    if (key == "file") continue;
    gains.entries_[key] = std::make_shared<const Entry>(Entry{scenario_path, key_path + "." + key, item.second});
  }
  return gains;
}

const ControllerGains::Entry& ControllerGains::Require(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw InputError(where_ + ": missing gain '" + key + "'");
  used_[key] = true;
  return *it->second;
}

double ControllerGains::Number(const std::string& key) const {
  const Entry& e = Require(key);
  return ReadFiniteDouble(e.path, e.node, e.key_path);
}

double ControllerGains::Number(const std::string& key, double fallback) const {
  return Has(key) ? Number(key) : fallback;
}

std::vector<double> ControllerGains::Numbers(const std::string& key, int size) const {
  const Entry& e = Require(key);
  return ReadDoubleList(e.path, e.node, e.key_path, size);
}

std::string ControllerGains::Text(const std::string& key, const std::string& fallback) const {
  if (!Has(key)) return fallback;
  const Entry& e = Require(key);
  return ReadString(e.path, e.node, e.key_path);
}

std::string ControllerGains::Where(const std::string& key) const {
  const Entry& e = Require(key);
  return YamlLocation(e.path, e.node);
}

std::string ControllerGains::KeyPath(const std::string& key) const { return Require(key).key_path; }

void ControllerGains::RejectUnused() const {
  for (const auto& [key, entry] : entries_) {
    if (!used_.count(key))
      ThrowYamlError(entry->path, entry->node, entry->key_path, "unknown gain for this controller");
  }
}

const std::vector<ControllerEntry>& ControllerCatalog() {
  static const std::vector<ControllerEntry> catalog = {
      {"pid", "four-loop PID baseline with attitude damping (controller-reconstruction.md 7)", MakePid},
      {"backstepping", "adaptive backstepping, least-parameter RBF networks, mass estimator (Zhou et al. 2017)",
       MakeBackstepping, true},
      {"backstepping_full_weights", "the same with classical RBF networks adapting every weight",
       MakeBacksteppingFullWeights, true},
  };
  return catalog;
}

bool UsesDerivativeSource(const std::string& name) {
  for (const ControllerEntry& entry : ControllerCatalog()) {
    if (entry.name == name) return entry.uses_derivative_source;
  }
  return false;
}

std::unique_ptr<Controller> MakeController(const std::string& name, const ControllerGains& gains,
                                           const ControllerContext& context) {
  std::vector<std::string> known;
  for (const ControllerEntry& entry : ControllerCatalog()) {
    if (entry.name == name) return entry.make(gains, context);
    known.push_back(entry.name);
  }
  throw InputError("unknown controller '" + name + "' (known: " + JoinNames(known) + ")");
}

}  // namespace heli
