#include "runtime/scenario/controller_registry.h"

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/control/backstepping_gain_table.h"
#include "runtime/control/pid_controller.h"
#include "runtime/io/yaml_input.h"
#include "runtime/io/yaml_options.h"
#include "runtime/scenario/backstepping_gains.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {

namespace {

void AppendSize(size_t size, std::string* text) { text->append(reinterpret_cast<const char*>(&size), sizeof size); }

// A YAML value as text that tells its kind and every scalar apart (sizes before contents).
void AppendValueText(const YAML::Node& node, std::string* text) {
  if (node.IsScalar()) {
    const std::string& scalar = node.Scalar();
    text->push_back('s');
    AppendSize(scalar.size(), text);
    text->append(scalar);
  } else if (node.IsSequence()) {
    text->push_back('q');
    AppendSize(node.size(), text);
    for (const auto& item : node) AppendValueText(item, text);
  } else if (node.IsMap()) {
    text->push_back('m');
    AppendSize(node.size(), text);
    for (const auto& item : node) {
      AppendValueText(item.first, text);
      AppendValueText(item.second, text);
    }
  } else {
    text->push_back('n');
    text->push_back(static_cast<char>(node.Type()));
  }
}

}  // namespace

struct ControllerGains::Entry {
  std::string path;      // file it came from
  std::string key_path;  // its key path there
  YAML::Node node;
  std::string value_text;  // the value, told apart from every other (ValuesText)

  // With its value's text made once (a campaign's cached gains files hand the same entries
  // to every run).
  static std::shared_ptr<const Entry> Make(std::string path, std::string key_path, YAML::Node node) {
    std::string value_text;
    AppendValueText(node, &value_text);
    return std::make_shared<const Entry>(
        Entry{std::move(path), std::move(key_path), std::move(node), std::move(value_text)});
  }
};

ControllerGains::ControllerGains() = default;
ControllerGains::~ControllerGains() = default;
ControllerGains::ControllerGains(const ControllerGains&) = default;
ControllerGains& ControllerGains::operator=(const ControllerGains&) = default;

bool ControllerGains::Has(const std::string& key) const { return entries_.count(key) > 0; }

namespace {

std::unique_ptr<Controller> MakePid(const ControllerGains& g, const ControllerContext& context) {
  // In a campaign, gains of the same values are read once (as the backstepping's).
  const PidGains gains = YamlFileCache::Derived<PidGains>("pid gains read: " + g.ValuesText(), [&] {
    PidGains read;
    g.Read(PidGainTable(), &read);
    return read;
  });
  return std::make_unique<PidController>(gains, context.input_limit);
}

}  // namespace

ControllerGains ControllerGains::Load(const std::string& scenario_path, const YAML::Node& node,
                                      const std::string& key_path) {
  ControllerGains gains;
  gains.where_ = scenario_path;
  gains.key_path_ = key_path;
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
    // In a campaign each gains file is read into entries once (its tree was copied and read
    // for every controller of every run's scenario: a quarter of a run's start-up).
    using FileEntries = std::vector<std::pair<std::string, std::shared_ptr<const Entry>>>;
    const FileEntries read = YamlFileCache::Derived<FileEntries>("gains file " + path, [&] {
      const YamlDocument doc = LoadYamlFile(path);
      if (!doc.root.IsMap()) ThrowYamlError(path, doc.root, "(top level)", "expected a map of gains");
      FileEntries entries;
      for (const auto& item : doc.root) {
        const std::string key = KeyName(path, item.first, "");
        entries.emplace_back(key, Entry::Make(path, key, item.second));
      }
      return entries;
    });
    for (const auto& [key, entry] : read) gains.entries_[key] = entry;
    gains.where_ += " (and " + path + ")";
    gains.files_.push_back(path);
  }
  for (const auto& item : node) {
    const std::string key = KeyName(scenario_path, item.first, key_path);
    if (key == "file") continue;
    gains.entries_[key] = Entry::Make(scenario_path, key_path + "." + key, item.second);
  }
  return gains;
}

const ControllerGains::Entry& ControllerGains::Require(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw InputError(where_, key_path_ + "." + key, "missing gain '" + key + "'");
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

void ControllerGains::ReadFields(const OptionTable& table, void* settings) const {
  for (const OptionField& f : table.fields()) {
    if (f.kind() == OptionField::Kind::kCustom) continue;
    if (f.is_inline()) {
      ReadFields(f.section(), f.Section(settings));
      continue;
    }
    const auto it = entries_.find(f.key());
    if (it == entries_.end()) {
      if (f.required()) throw InputError(where_, key_path_ + "." + f.key(), "missing gain '" + f.key() + "'");
      continue;
    }
    used_[f.key()] = true;
    const Entry& e = *it->second;
    ReadOptionField(e.path, e.node, e.key_path, f, settings);
  }
}

void ControllerGains::RunChecks(const OptionTable& table, const void* settings) const {
  for (const OptionField& f : table.fields()) {
    if (f.is_inline()) RunChecks(f.section(), f.Section(settings));
  }
  for (const OptionCheck& c : table.checks()) {
    const std::string problem = c.problem(settings);
    if (problem.empty()) continue;
    const auto it = entries_.find(c.key);
    if (it == entries_.end()) throw InputError(where_, key_path_ + "." + c.key, problem);
    ThrowYamlError(it->second->path, it->second->node, it->second->key_path, problem);
  }
}

void ControllerGains::Read(const OptionTable& table, void* settings) const {
  ReadFields(table, settings);
  RejectUnused();
  RunChecks(table, settings);
}

std::string ControllerGains::ValuesText() const {
  size_t size = 0;
  for (const auto& [key, entry] : entries_) size += sizeof(size_t) + key.size() + entry->value_text.size();
  std::string text;
  text.reserve(size);
  for (const auto& [key, entry] : entries_) {
    AppendSize(key.size(), &text);
    text.append(key);
    text.append(entry->value_text);
  }
  return text;
}

ControllerGains ControllerGains::WithNumber(const std::string& key, double value, const std::string& source) const {
  ControllerGains copy = *this;
  copy.entries_[key] = Entry::Make(source, key, YAML::Node(FormatDouble(value)));
  copy.used_.erase(key);
  return copy;
}

namespace {

// The PID's tuning: the four loops as a practitioner tunes them (docs/tuning.md).  The x
// and y outer loops share their gains, roll and pitch their damping: with the nose along
// each leg a square barely excites body-lateral motion, and free lateral gains drift to
// useless values.  Bounds [normalised input per SI error] are wide; the tuner's gain range
// (a factor about the start) is what binds in practice.  The collective trim is not tuned.
std::vector<TunableGain> PidTunableGains() {
  return {{"kp_z_per_m", {"kp_z_per_m"}, 0.01, 10.0},
          {"ki_z_per_m_s", {"ki_z_per_m_s"}, 1e-4, 2.0},
          {"kd_z_s_per_m", {"kd_z_s_per_m"}, 1e-3, 5.0},
          {"kp_xy_per_m", {"kp_x_per_m", "kp_y_per_m"}, 0.01, 10.0},
          {"ki_xy_per_m_s", {"ki_x_per_m_s", "ki_y_per_m_s"}, 1e-4, 2.0},
          {"kd_xy_s_per_m", {"kd_x_s_per_m", "kd_y_s_per_m"}, 0.01, 10.0},
          {"k_attitude_per_rad", {"k_pitch_per_rad", "k_roll_per_rad"}, 0.05, 10.0},
          {"k_attitude_rate_s_per_rad", {"k_pitch_rate_s_per_rad", "k_roll_rate_s_per_rad"}, 0.005, 2.0},
          {"kp_yaw_per_rad", {"kp_yaw_per_rad"}, 0.05, 20.0},
          {"ki_yaw_per_rad_s", {"ki_yaw_per_rad_s"}, 1e-4, 2.0},
          {"kd_yaw_s_per_rad", {"kd_yaw_s_per_rad"}, 1e-3, 2.0}};
}

// The backstepping's tuning (both network variants): the feedback gains of every step,
// north and east sharing theirs, p and q theirs; the T_int V_e cross-term weight
// (linear, [0, 1]); and the command filters' bandwidths (they set the virtual-control
// derivatives with controller.derivatives: filter, and nothing with analytic).  The
// adaptive constants (epsilon, zeta, xi, the mass and heave-bias estimators) are the
// paper's and the estimators' own business, not the tuner's.  Units: docs/backstepping.md.
std::vector<TunableGain> BacksteppingTunableGains() {
  return {{"k_p", {"k_p_north", "k_p_east"}, 0.1, 10.0},
          {"k_v", {"k_v_north", "k_v_east"}, 1.0, 150.0},
          {"k_r", {"k_r_north", "k_r_east"}, 0.5, 50.0},
          {"k_w", {"k_w_p", "k_w_q"}, 2.0, 200.0},
          {"k_z", {"k_z"}, 0.2, 10.0},
          {"k_psi", {"k_psi"}, 0.2, 20.0},
          {"k_yaw_rate", {"k_yaw_rate"}, 1.0, 50.0},
          {"cross_term_weight", {"cross_term_weight"}, 0.0, 1.0, false},
          {"filter_v_natural_frequency_rad_s", {"filter_v_natural_frequency_rad_s"}, 5.0, 200.0},
          {"filter_r_natural_frequency_rad_s", {"filter_r_natural_frequency_rad_s"}, 10.0, 400.0},
          {"filter_psi_natural_frequency_rad_s", {"filter_psi_natural_frequency_rad_s"}, 5.0, 200.0},
          // Acts with disturbance_compensation or the model source (otherwise a flat direction).
          {"disturbance_observer_bandwidth_rad_s", {"disturbance_observer_bandwidth_rad_s"}, 0.1, 10.0}};
}

}  // namespace

const std::vector<ControllerEntry>& ControllerCatalog() {
  static const std::vector<ControllerEntry> catalog = {
      {"pid", "four-loop PID baseline with attitude damping (controller-reconstruction.md 7)", MakePid, false,
       PidTunableGains(), PidGainTable},
      {"backstepping", "adaptive backstepping, least-parameter RBF networks, mass estimator (Zhou et al. 2017)",
       MakeBackstepping, true, BacksteppingTunableGains(),
       []() -> const OptionTable& { return BacksteppingGainTable(NetworkKind::kLeastParameter); }},
      {"backstepping_full_weights", "the same with classical RBF networks adapting every weight",
       MakeBacksteppingFullWeights, true, BacksteppingTunableGains(),
       []() -> const OptionTable& { return BacksteppingGainTable(NetworkKind::kFullWeights); }},
  };
  return catalog;
}

const ControllerEntry& FindController(const std::string& name) {
  std::vector<std::string> known;
  for (const ControllerEntry& entry : ControllerCatalog()) {
    if (entry.name == name) return entry;
    known.push_back(entry.name);
  }
  throw InputError("unknown controller '" + name + "' (known: " + JoinNames(known) + ")");
}

bool UsesDerivativeSource(const std::string& name) {
  for (const ControllerEntry& entry : ControllerCatalog()) {
    if (entry.name == name) return entry.uses_derivative_source;
  }
  return false;
}

std::unique_ptr<Controller> MakeController(const std::string& name, const ControllerGains& gains,
                                           const ControllerContext& context) {
  return FindController(name).make(gains, context);
}

}  // namespace heli
