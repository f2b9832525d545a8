#include "runtime/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/yaml_input.h"
#include "runtime/io/yaml_options.h"
#include "runtime/io/yaml_overrides.h"
#include "runtime/model/trim.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/scenario_options.h"
#include "runtime/scenario/sensor_files.h"
#include "runtime/simulation/actuators.h"
#include "runtime/simulation/option_tables.h"
#include "runtime/simulation/reference_files.h"

namespace heli {
namespace {

std::string Join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

// Field `key` of `table` from map `node` (at `key_path`) into `object`, if given; a
// required field not given is "missing".
void ReadField(const std::string& path, const YAML::Node& node, const std::string& key_path, const OptionTable& table,
               const std::string& key, void* object) {
  const OptionField& f = *table.Find(key);
  const YAML::Node child = node[key];
  if (!child.IsDefined() || child.IsNull()) {
    if (f.required()) RequireKey(path, node, key_path, key);  // throws "missing"
    return;
  }
  ReadOptionField(path, child, Join(key_path, key), f, object);
}

// The parameter set named at key `name`: a shipped set's name, or a file relative to the
// scenario.  A set that does not exist is an error at this key.
ParameterSet LoadScenarioParameterSet(const std::string& path, const YAML::Node& node, const std::string& key,
                                      const std::string& name) {
  const std::string set = ReadString(path, RequireKey(path, node, key, name), Join(key, name));
  const std::string file = ResolveParameterFile(IsParameterSetName(set) ? set : ResolveRelativeTo(path, set));
  // In a campaign the set is read once (the file's tree copied and parsed into values once,
  // not once per run: a third of a run's start-up).
  return YamlFileCache::Derived<ParameterSet>("parameter set " + file, [&] {
    if (!std::ifstream(file)) {
      ThrowYamlError(path, node[name], Join(key, name),
                     "no parameter set '" + set + "' (" + file + " cannot be read; shipped sets are in " +
                         BuiltinParameterDirectory() + ")");
    }
    return LoadParameterSet(file);
  });
}

// The index of the helicopter-model parameter `name_node` names; an error at `key_path`
// listing the parameters otherwise.
int RequireParameter(const std::string& path, const YAML::Node& name_node, const std::string& key_path) {
  const int index = FindParameter(ReadString(path, name_node, key_path));
  if (index < 0) {
    ThrowYamlError(
        path, name_node, key_path,
        "not a parameter of the helicopter model (parameters: " + JoinNames(PlantParameterTable().Keys()) + ")");
  }
  return index;
}

// controller.design_parameters (a set name or a file relative to the scenario; default:
// the plant's set) and controller.design_parameter_scale (name: factor > 0; each scaled
// value must stay inside the parameter's physical range).
void LoadDesignParameters(const std::string& path, const YAML::Node& controller, Scenario* s) {
  const std::string key = "controller";
  if (controller["design_parameters"]) {
    s->design_parameters = LoadScenarioParameterSet(path, controller, key, "design_parameters");
  } else {
    s->design_parameters = s->parameters;
  }
  const YAML::Node scale = controller["design_parameter_scale"];
  if (!scale) return;
  const std::string scale_key = key + ".design_parameter_scale";
  if (!scale.IsMap()) ThrowYamlError(path, scale, scale_key, "expected a map of parameter name: factor");
  for (const auto& item : scale) {
    const std::string name = KeyName(path, item.first, scale_key);
    const std::string item_key = scale_key + "." + name;
    const int index = RequireParameter(path, item.first, item_key);
    const double factor = ReadBoundedDouble(path, item.second, item_key, 0.0, true);
    double& value = s->design_parameters.values(index);
    value *= factor;
    CheckParameterRange(plant::parameter::kInfo[index], value, YamlLocation(path, item.second), item_key);
    s->design_parameter_scale.emplace_back(name, factor);
  }
}

// `plant_parameters:` {name: value}: the plant's (the truth's) values replaced by name, each
// in its physical range; the design model, read before, keeps the set's values.
void LoadPlantParameters(const std::string& path, const YAML::Node& node, Scenario* s) {
  const std::string key = "plant_parameters";
  if (!node.IsMap()) ThrowYamlError(path, node, key, "expected a map of parameter name: value");
  for (const auto& item : node) {
    const std::string name = KeyName(path, item.first, key);
    const std::string item_key = key + "." + name;
    const int index = RequireParameter(path, item.first, item_key);
    const double value = ReadFiniteDouble(path, item.second, item_key);
    CheckParameterRange(plant::parameter::kInfo[index], value, YamlLocation(path, item.second), item_key);
    s->parameters.values(index) = value;
    s->plant_parameters.emplace_back(name, value);
  }
}

// `simulation:` and `envelope:` (duration_s already read).
void LoadSimulationOptions(const std::string& path, const YAML::Node& root, SimulationOptions* sim) {
  if (const YAML::Node n = root["simulation"]) ReadOptions(path, n, "simulation", SimulationOptionTable(), sim);
  if (sim->duration_s < sim->control_period_s) {
    ThrowYamlError(path, root["duration_s"], "duration_s",
                   FormatNumber(sim->duration_s) + " s is shorter than one control period (" +
                       FormatNumber(sim->control_period_s) + " s): the run would have no sample");
  }
  if (const YAML::Node n = root["envelope"]) ReadOptions(path, n, "envelope", EnvelopeOptionTable(), &sim->envelope);
}

// `events:` (mass changes).
void LoadEvents(const std::string& path, const YAML::Node& root, SimulationOptions* sim) {
  const YAML::Node events = root["events"];
  if (!events) return;
  if (!events.IsSequence()) ThrowYamlError(path, events, "events", "expected a list of events");
  for (size_t i = 0; i < events.size(); ++i) {
    const std::string k = "events[" + std::to_string(i) + "]";
    MassChange change;
    ReadOptions(path, events[i], k, MassChangeOptionTable(), &change);
    const YAML::Node type = RequireKey(path, events[i], k, "type");
    if (ReadString(path, type, k + ".type") != "mass_change") {
      ThrowYamlError(path, type, k + ".type", "'" + type.Scalar() + "' is not one of: mass_change");
    }
    sim->mass_changes.push_back(change);
  }
}

// `controller:`: name, derivative source, design model, gains.
void LoadController(const std::string& path, const YAML::Node& root, Scenario* s) {
  const YAML::Node controller = RequireKey(path, root, "", "controller");
  ReadOptions(path, controller, "controller", ControllerSectionTable(), s);
  LoadDesignParameters(path, controller, s);
  s->simulation.estimation.observer_parameters = s->design_parameters.values;
  if (const YAML::Node gains = controller["gains"]) {
    std::vector<std::string> names;
    for (const ControllerEntry& e : ControllerCatalog()) names.push_back(e.name);
    RequireMapWithKeys(path, gains, "controller.gains", names);
    for (const auto& item : gains) {
      const std::string name = KeyName(path, item.first, "controller.gains");
      s->controller_gains[name] = ControllerGains::Load(path, item.second, "controller.gains." + name);
    }
  }
}

// `metrics:`: the window, clipped to the run, holding at least one control sample.
void LoadMetricsWindow(const std::string& path, const YAML::Node& root, SimulationOptions* sim) {
  sim->metrics_start_s = 0.0;
  sim->metrics_end_s = sim->duration_s;
  const YAML::Node n = root["metrics"];
  if (!n) return;
  ReadOptions(path, n, "metrics", MetricsOptionTable(), sim);
  // A window that starts after the run would evaluate no sample and report every error
  // as 0.
  if (sim->metrics_start_s > sim->duration_s + kSampleTimeTolerance_s) {
    ThrowYamlError(path, n["window_start_s"], "metrics.window_start_s",
                   FormatNumber(sim->metrics_start_s) + " s is after the end of the run (duration_s " +
                       FormatNumber(sim->duration_s) + " s): the window would hold no sample");
  }
  // A window reaching past the end of the run is clipped to it (so that shortening a
  // run with --set duration_s=... needs no second override).
  sim->metrics_end_s = std::min(sim->duration_s, sim->metrics_end_s);
  // The controller is sampled at k dt: a window between two samples holds none, and every
  // error of it would read 0.
  const double dt = sim->control_period_s;
  const long first = std::max(0L, static_cast<long>(std::ceil((sim->metrics_start_s - kSampleTimeTolerance_s) / dt)));
  bool holds_sample = false;
  for (long k = std::max(0L, first - 1); k <= first + 1 && !holds_sample; ++k) {
    const double t = k * dt;
    holds_sample =
        t >= sim->metrics_start_s - kSampleTimeTolerance_s && t <= sim->metrics_end_s + kSampleTimeTolerance_s;
  }
  if (!holds_sample) {
    const YAML::Node at = n["window_end_s"] ? n["window_end_s"] : n["window_start_s"];
    ThrowYamlError(path, at ? at : n,
                   at == n["window_end_s"] && n["window_end_s"] ? "metrics.window_end_s" : "metrics.window_start_s",
                   "the window " + FormatNumber(sim->metrics_start_s, 6) + " to " +
                       FormatNumber(sim->metrics_end_s, 6) + " s holds no control sample (one every " +
                       FormatNumber(dt) + " s): every error would read 0");
  }
}

// The plant (the truth) trimmed on the reference's velocity and heading at t = 0.
TrimResult TrimAtReferenceStart(const Scenario& s) {
  const ReferenceSample r0 = s.reference->Evaluate(0.0);
  TrimCondition condition;
  condition.velocity_ned_mps = r0.velocity;
  condition.yaw_rad = r0.yaw;
  return SolveTrim(PlantModel(s.parameters.values), condition);
}

// `initial_state:` trimmed on the reference's start and/or given state by state.
void LoadInitialState(const std::string& path, const YAML::Node& root, Scenario* s) {
  const YAML::Node initial = RequireKey(path, root, "", "initial_state");
  InitialStateOptions o;
  ReadOptions(path, initial, "initial_state", InitialStateTable(), &o);
  const ReferenceSample r0 = s->reference->Evaluate(0.0);
  if (o.trim) s->initial_state = TrimAtReferenceStart(*s).state;
  s->initial_state.segment<3>(plant::state::kNorth) = r0.position;
  for (int i = 0; i < kNumStates; ++i) {
    if (initial[plant::state::kInfo[i].name]) s->initial_state(i) = o.state(i);
  }
}

// `excitation:` (runtime/simulation/excitation.h): every signal inside the run and below the Nyquist
// frequency of the control period; open loop starts in trim and adds the excitation to the
// trim input at the reference's start.
void LoadScenarioExcitation(const std::string& path, const YAML::Node& root, Scenario* scenario) {
  const YAML::Node node = root["excitation"];
  const std::string key = "excitation";
  SimulationOptions& sim = scenario->simulation;
  ExcitationOptions e = LoadExcitationOptions(path, node, key);
  for (int i = 0; i < kNumInputs; ++i) {
    const char* input = plant::input::kInfo[i].name;
    for (size_t k = 0; k < e.signals[i].size(); ++k) {
      if (e.signals[i][k].end_s() > sim.duration_s + kSampleTimeTolerance_s) {
        ThrowYamlError(path, node[input][k], key + "." + input + "." + std::to_string(k),
                       "ends at " + FormatNumber(e.signals[i][k].end_s()) + " s, after the run (duration_s " +
                           FormatNumber(sim.duration_s) + " s)");
      }
    }
  }
  for (size_t k = 0; k < e.multisines.size(); ++k) {
    if (e.multisines[k].end_s() > sim.duration_s + kSampleTimeTolerance_s) {
      ThrowYamlError(path, node["multisines"][k], key + ".multisines." + std::to_string(k),
                     "ends at " + FormatNumber(e.multisines[k].end_s()) + " s, after the run (duration_s " +
                         FormatNumber(sim.duration_s) + " s)");
    }
  }
  const std::string problem = ExcitationSamplingProblem(e, sim.control_period_s);
  if (!problem.empty()) ThrowYamlError(path, node, key, problem + " (simulation.control_period_s)");
  if (e.mode == ExcitationMode::kOpenLoop) {
    const YAML::Node trim = root["initial_state"]["trim"];
    if (!trim || !ReadBool(path, trim, "initial_state.trim")) {
      ThrowYamlError(path, node["mode"], key + ".mode",
                     "open_loop flies the trim input plus the excitation: the helicopter must start in trim "
                     "(initial_state.trim: true)");
    }
    e.open_loop_trim_input = TrimAtReferenceStart(*scenario).input;
  }
  sim.excitation = std::move(e);
}

// The gains of every controller the scenario lists are checked, not only those of the one
// it flies (`--controller` may pick any of them): each controller is built once from its
// gains, with the command-filter derivatives that every controller accepts (a scenario with
// `derivatives: analytic` may list a controller that only flies with the filter).
void CheckListedGains(const Scenario& s) {
  for (const auto& [name, gains] : s.controller_gains) {
    ControllerContext context = ScenarioControllerContext(s);
    if (name != s.controller_name) context.derivatives = DerivativeSource::kFilter;
    MakeController(name, ControllerGains(gains), context);
  }
}

Scenario LoadValidated(const std::string& path, const YAML::Node& root, const std::vector<std::string>& overrides) {
  const OptionTable& table = ScenarioOptionTable();
  RequireMapWithKeys(path, root, "", table.Keys());
  Scenario s;
  s.path = path;
  s.overrides = overrides;
  for (const char* key : {"name", "description", "duration_s"}) ReadField(path, root, "", table, key, &s);
  SimulationOptions& sim = s.simulation;
  s.parameters = LoadScenarioParameterSet(path, root, "", "parameters");
  LoadSimulationOptions(path, root, &sim);
  s.reference = LoadReference(path, RequireKey(path, root, "", "reference"), &s.reference_type);
  LoadEvents(path, root, &sim);
  if (const YAML::Node n = root["wind"]) ReadOptions(path, n, "wind", WindOptionTable(), &s.wind);
  if (const YAML::Node n = root["actuators"]) sim.actuators = LoadActuatorOptions(path, n, "actuators");
  if (const YAML::Node n = root["sensors"]) sim.estimation.sensors = LoadScenarioSensors(path, n);
  if (const YAML::Node n = root["estimator"])
    ReadOptions(path, n, "estimator", EstimationOptionTable(), &sim.estimation);
  LoadController(path, root, &s);
  if (const YAML::Node n = root["plant_parameters"]) LoadPlantParameters(path, n, &s);  // after the design model
  LoadMetricsWindow(path, root, &sim);
  LoadInitialState(path, root, &s);
  if (root["excitation"]) LoadScenarioExcitation(path, root, &s);
  // The loop gain scales the command's deviation from the trim at the start.
  if (sim.loop_gain != 1.0) sim.loop_gain_trim_input = TrimAtReferenceStart(s).input;
  CheckListedGains(s);
  return s;
}

}  // namespace

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YamlDocument doc = LoadYamlFile(path);
  for (const std::string& o : overrides) ApplyOverride(doc.root, o);
  try {
    return LoadValidated(path, doc.root, overrides);
  } catch (const InputError& e) {
    RethrowNamingOverride(e, overrides);
  }
}

ExcitationOptions LoadExcitationFile(const std::string& path, const std::vector<std::string>& overrides) {
  YamlDocument doc = LoadYamlFile(path);
  for (const std::string& o : overrides) ApplyOverride(doc.root, o);
  try {
    if (!doc.root.IsMap()) ThrowYamlError(path, doc.root, "", "expected a map with an excitation: section");
    return LoadExcitationOptions(path, RequireKey(path, doc.root, "", "excitation"), "excitation");
  } catch (const InputError& e) {
    RethrowNamingOverride(e, overrides);
  }
}

SimulationResult SimulateScenario(const Scenario& scenario, const Controller& controller, FlightRecorder* recorder) {
  return Simulate(PlantModel(scenario.parameters.values), controller, *scenario.reference,
                  WindField(scenario.wind, scenario.simulation.control_period_s), scenario.initial_state,
                  scenario.simulation, recorder);
}

ControllerGains ScenarioControllerGains(const Scenario& scenario, const std::string& name) {
  // A copy per controller built: the gains record which keys were read, and a scenario
  // may build controllers from several threads.
  const auto found = scenario.controller_gains.find(name);
  return found != scenario.controller_gains.end()
             ? found->second
             : ControllerGains::Load(scenario.path, YAML::Node(), "controller.gains." + name);
}

ControllerContext ScenarioControllerContext(const Scenario& scenario) {
  ControllerContext context;
  context.control_period_s = scenario.simulation.control_period_s;
  context.input_limit = scenario.simulation.input_limit;
  context.design_parameters = scenario.design_parameters.values;
  context.derivatives = scenario.derivatives;
  return context;
}

std::unique_ptr<Controller> MakeScenarioController(const Scenario& scenario, const std::string& name,
                                                   const ControllerGains& gains) {
  return MakeController(name, gains, ScenarioControllerContext(scenario));
}

std::unique_ptr<Controller> MakeScenarioController(const Scenario& scenario, const std::string& name) {
  const std::string chosen = name.empty() ? scenario.controller_name : name;
  return MakeScenarioController(scenario, chosen, ScenarioControllerGains(scenario, chosen));
}

std::vector<std::string> WithParameterSet(const std::string& set, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    if (o.rfind("parameters=", 0) == 0) throw InputError("--params and --set " + o + ": give the plant's set once");
  }
  const std::string value = IsParameterSetName(set) ? set : std::filesystem::absolute(set).string();
  std::string quoted = "\"";
  for (const char c : value) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  std::vector<std::string> all = {"parameters=" + quoted + "\""};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return all;
}

}  // namespace heli
