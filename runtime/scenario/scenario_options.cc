#include "runtime/scenario/scenario_options.h"

#include <yaml-cpp/yaml.h>

#include <sstream>

#include "generated/helicopter/model_info.h"
#include "runtime/estimation/sensor_options.h"
#include "runtime/estimation/state_estimation.h"
#include "runtime/model/parameter_set.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/scenario.h"
#include "runtime/simulation/option_tables.h"

namespace heli {
namespace {

std::vector<std::string> Split(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream in(key);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

std::string JoinFrom(const std::vector<std::string>& parts, size_t first) {
  std::string key;
  for (size_t i = first; i < parts.size(); ++i) key += (key.empty() ? "" : ".") + parts[i];
  return key;
}

// The scalar at `node` (a type key), or "" if it is not one.
std::string ScalarOf(const YAML::Node& node) { return node.IsDefined() && node.IsScalar() ? node.Scalar() : ""; }

// The list element `index` (text) of `list`, or an undefined node.
YAML::Node Element(const YAML::Node& list, const std::string& index) {
  char* end = nullptr;
  const long i = std::strtol(index.c_str(), &end, 10);
  if (!list.IsDefined() || !list.IsSequence() || *end != '\0' || index.empty() || i < 0 ||
      i >= static_cast<long>(list.size())) {
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return list[static_cast<size_t>(i)];
}

const OptionTable* ReferenceTable(const std::string& type) {
  if (type == "hover") return &HoverReferenceTable();
  if (type == "square") return &SquareReferenceTable();
  if (type == "spiral") return &SpiralReferenceTable();
  if (type == "figure_eight") return &FigureEightReferenceTable();
  if (type == "waypoints") return &WaypointsReferenceTable();
  if (type == "csv") return &CsvReferenceTable();
  return nullptr;
}

}  // namespace

const OptionTable& ControllerSectionTable() {
  using O = Scenario;
  static const OptionTable table = OptionTable::Of<O>(
      "controller",
      {
          Text(&O::controller_name, "name", "the controller flown (`heli sim --controller` overrides)").Required(),
          Choice(&O::derivatives, "derivatives", EnumChoices(DerivativeSourceNames(), StringToDerivativeSource),
                 "source of the backstepping virtual-control derivatives (docs/backstepping.md)"),
          Custom("gains", "", "map of controller: gains",
                 "each controller's gains; `file:` names gains files (relative to the scenario) the inline ones "
                 "override"),
          Custom("design_parameters", "", "text",
                 "what the controllers believe the helicopter is: a set's name or a file (default: parameters)"),
          Custom("design_parameter_scale", "", "map of parameter: factor",
                 "multiplies design parameters by name (a design model wrong by a factor); each scaled value in "
                 "its physical range"),
      });
  return table;
}

const OptionTable& InitialStateTable() {
  using O = InitialStateOptions;
  static const OptionTable table = [] {
    std::vector<OptionField> fields = {Flag(&O::trim, "trim",
                                            "start trimmed at the reference's start position, velocity and heading, "
                                            "with the initial true mass")};
    for (int i = 0; i < kNumStates; ++i) {
      const gen::VariableInfo& info = plant::state::kInfo[i];
      fields.push_back(NumberAt<O>([i](O& o) -> double& { return o.state(i); }, info.name, info.unit, AnyFinite(),
                                   "this state, applied after the trim"));
    }
    return OptionTable::Of<O>("initial state", std::move(fields));
  }();
  return table;
}

const OptionTable& PlantParameterTable() {
  static const OptionTable table = [] {
    std::vector<OptionField> fields;
    for (int i = 0; i < kNumParameters; ++i) {
      const gen::ParameterInfo& info = plant::parameter::kInfo[i];
      fields.push_back(NumberAt<ParameterVector>([i](ParameterVector& p) -> double& { return p(i); }, info.name,
                                                 info.unit, ParameterRange(info), info.description));
    }
    return OptionTable::Of<ParameterVector>("plant parameters", std::move(fields));
  }();
  return table;
}

const OptionTable& DesignScaleTable() {
  static const OptionTable table = [] {
    std::vector<OptionField> fields;
    for (int i = 0; i < kNumParameters; ++i) {
      fields.push_back(NumberAt<ParameterVector>([i](ParameterVector& p) -> double& { return p(i); },
                                                 plant::parameter::kInfo[i].name, "", Above(0.0),
                                                 "factor on this design parameter"));
    }
    return OptionTable::Of<ParameterVector>("design parameter scale", std::move(fields));
  }();
  return table;
}

const OptionTable& ScenarioOptionTable() {
  using O = Scenario;
  static const OptionTable table = OptionTable::Of<O>(
      "scenario",
      {
          Text(&O::name, "name", "the scenario's name").Required(),
          Text(&O::description, "description", "what it flies"),
          NumberAt<O>([](O& s) -> double& { return s.simulation.duration_s; }, "duration_s", "s",
                      Above(0.0).AtMost(kMaxDuration_s), "length of the run")
              .Required(),
          Custom("parameters", "", "text", "a parameter set's name (params/) or a file relative to the scenario")
              .Required(),
          SectionAt<O>([](O& s) -> void* { return &s.parameters.values; }, "plant_parameters", PlantParameterTable,
                       "the plant's (the truth's) values replaced by name; the design model keeps the set's"),
          SectionAt<O>([](O& s) -> void* { return &s.simulation; }, "simulation", SimulationOptionTable,
                       "control period, plant substeps, input limit, delay, loop gain"),
          SectionAt<O>([](O& s) -> void* { return &s.simulation.envelope; }, "envelope", EnvelopeOptionTable,
                       "divergence limits"),
          Custom("initial_state", "", "map", "trimmed on the reference's start and/or given state by state").Required(),
          Custom("reference", "", "map", "what to follow: hover, square, spiral, waypoints, figure_eight, csv")
              .Required(),
          Custom("events", "", "list", "mass changes (the airdrop)"),
          Section(&O::wind, "wind", WindOptionTable, "steady wind, gust, turbulence"),
          Group<O>("controller", ControllerSectionTable, "name, derivative source, design model, gains").Required(),
          SectionAt<O>([](O& s) -> void* { return &s.simulation; }, "metrics", MetricsOptionTable,
                       "window of the tracking metrics"),
          SectionAt<O>([](O& s) -> void* { return &s.simulation.actuators; }, "actuators", ActuatorSectionTable,
                       "servos, rate limits and delays per input; ideal by default"),
          SectionAt<O>(
              [](O& s) -> void* { return &s.simulation.estimation.sensors; }, "sensors", SensorOptionTable,
              "a preset name or sensor-set file, {preset or file, seed, faults}, or the inline sensors; all off by "
              "default (docs/estimator.md)"),
          SectionAt<O>([](O& s) -> void* { return &s.simulation.estimation; }, "estimator", EstimationOptionTable,
                       "what the controllers read: the truth, or the EKF's estimate (docs/estimator.md)"),
          SectionAt<O>([](O& s) -> void* { return &s.simulation.excitation; }, "excitation", ExcitationOptionTable,
                       "designed inputs for system identification"),
      });
  return table;
}

const OptionField* FindScenarioOption(const YAML::Node& root, const std::string& key) {
  const std::vector<std::string> parts = Split(key);
  if (parts.empty()) return nullptr;
  const std::string& first = parts[0];
  if (first == "reference" && parts.size() >= 2) {
    const YAML::Node reference = root.IsMap() ? root["reference"] : YAML::Node();
    const std::string type = ScalarOf(reference.IsDefined() && reference.IsMap() ? reference["type"] : YAML::Node());
    if (type == "waypoints" && parts[1] == "points" && parts.size() >= 4) {
      return FindOption(WaypointTable(), JoinFrom(parts, 3));
    }
    const OptionTable* table = ReferenceTable(type);
    return table ? FindOption(*table, JoinFrom(parts, 1)) : nullptr;
  }
  if (first == "controller" && parts.size() >= 3 && parts[1] == "gains") {
    for (const ControllerEntry& entry : ControllerCatalog()) {
      if (entry.name == parts[2] && entry.gain_table) return FindOption(entry.gain_table(), JoinFrom(parts, 3));
    }
    return nullptr;
  }
  if (first == "controller" && parts.size() >= 3 && parts[1] == "design_parameter_scale") {
    return FindOption(DesignScaleTable(), JoinFrom(parts, 2));
  }
  if (first == "initial_state" && parts.size() >= 2) return FindOption(InitialStateTable(), JoinFrom(parts, 1));
  if (first == "events" && parts.size() >= 3) return FindOption(MassChangeOptionTable(), JoinFrom(parts, 2));
  if (first == "excitation" && parts.size() >= 4 && parts[1] == "multisines") {
    return FindOption(MultisineTable(), JoinFrom(parts, 3));
  }
  if (first == "excitation" && parts.size() >= 4) {
    const YAML::Node excitation = root.IsMap() ? root["excitation"] : YAML::Node();
    const YAML::Node signal =
        Element(excitation.IsDefined() && excitation.IsMap() ? excitation[parts[1]] : YAML::Node(), parts[2]);
    const std::string type = ScalarOf(signal.IsDefined() && signal.IsMap() ? signal["type"] : YAML::Node());
    if (type == "sweep") return FindOption(SweepTable(), JoinFrom(parts, 3));
    if (type == "3211" || type == "doublet") return FindOption(PulsesTable(), JoinFrom(parts, 3));
    return nullptr;
  }
  return FindOption(ScenarioOptionTable(), key);
}

const std::vector<OptionDocSection>& OptionDocSections() {
  static const std::vector<OptionDocSection> sections = [] {
    const std::string scenarios = "docs/scenarios.md", estimator = "docs/estimator.md";
    std::vector<OptionDocSection> s = {
        {scenarios, "scenario", "", &ScenarioOptionTable(), false},
        {scenarios, "simulation", "simulation", &SimulationOptionTable()},
        {scenarios, "envelope", "envelope", &EnvelopeOptionTable()},
        {scenarios, "metrics", "metrics", &MetricsOptionTable()},
        {scenarios, "initial_state", "initial_state", &InitialStateTable()},
        {scenarios, "events", "", &MassChangeOptionTable()},
        {scenarios, "wind", "wind", &WindOptionTable()},
        {scenarios, "controller", "controller", &ControllerSectionTable()},
        {scenarios, "reference.hover", "reference", &HoverReferenceTable()},
        {scenarios, "reference.square", "reference", &SquareReferenceTable()},
        {scenarios, "reference.spiral", "reference", &SpiralReferenceTable()},
        {scenarios, "reference.figure_eight", "reference", &FigureEightReferenceTable()},
        {scenarios, "reference.waypoints", "reference", &WaypointsReferenceTable()},
        {scenarios, "reference.points", "", &WaypointTable()},
        {scenarios, "reference.csv", "reference", &CsvReferenceTable()},
        {scenarios, "actuators", "actuators", &ActuatorSectionTable(), false},
        {scenarios, "actuators.block", "", &ActuatorChannelOptionTable()},
        {scenarios, "excitation", "excitation", &ExcitationOptionTable()},
        {scenarios, "excitation.sweep", "", &SweepTable()},
        {scenarios, "excitation.pulses", "", &PulsesTable()},
        {scenarios, "excitation.multisine", "", &MultisineTable()},
        {estimator, "sensors", "sensors", &SensorOptionTable()},
        {estimator, "estimator", "estimator", &EstimationOptionTable()},
    };
    for (const ControllerEntry& entry : ControllerCatalog()) {
      if (!entry.gain_table) continue;
      const std::string doc = entry.name == "pid" ? "docs/pid-baseline.md" : "docs/backstepping.md";
      s.push_back({doc, "gains." + entry.name, "", &entry.gain_table()});
    }
    return s;
  }();
  return sections;
}

}  // namespace heli
