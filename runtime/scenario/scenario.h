// Scenario files: everything one simulation needs, in YAML (format: docs/scenarios.md).
//
//   name, description, duration_s, parameters (a set name or file), plant_parameters
//   (the plant's values replaced by name), simulation
//   (control period, plant substeps, input limit), envelope (divergence limits),
//   initial_state (trim on the reference and/or explicit states), reference (hover,
//   square, spiral, waypoints stopped at or flown through, figure-eight, CSV samples),
//   events (mass changes), wind (steady, gust, turbulence),
//   controller (name, derivative source, gains per controller), metrics (window),
//   excitation (designed inputs for identification, runtime/simulation/excitation.h).
//
// Loading is strict: an unknown key, a wrong type, a missing field or an impossible
// value is an InputError naming the file, the line and the key.  Overrides "KEY=VALUE"
// (`heli sim --set`) replace any field by its dotted key path before validation, so
// they are checked the same way; an error caused by one names it.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/control/controller.h"
#include "runtime/control/controller_types.h"
#include "runtime/model/parameter_set.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/simulation/reference_trajectory.h"
#include "runtime/simulation/simulator.h"
#include "runtime/simulation/wind_field.h"

namespace heli {

struct Scenario {
  std::string path;
  std::string name;
  std::string description;
  std::vector<std::string> overrides;  // as given, "KEY=VALUE"
  ParameterSet parameters;             // the plant: the truth, which only the simulator reads
  // plant_parameters: values of the plant replaced by name, as given, in file order (not
  // of the design model: the controllers keep believing the set).
  std::vector<std::pair<std::string, double>> plant_parameters;
  // What the controllers believe (controller.design_parameters and
  // controller.design_parameter_scale): values already scaled; `name` and `path` of the set.
  ParameterSet design_parameters;
  std::vector<std::pair<std::string, double>> design_parameter_scale;  // as given, in file order
  SimulationOptions simulation;
  StateVector initial_state = StateVector::Zero();
  std::shared_ptr<const ReferenceTrajectory> reference;
  std::string reference_type;
  WindOptions wind;
  std::string controller_name;
  DerivativeSource derivatives = DerivativeSource::kFilter;  // controller.derivatives
  // controller.gains, by controller name, with their gains files read (their values are
  // checked when the controller is built).
  std::map<std::string, ControllerGains> controller_gains;
};

// Loads and validates a scenario; `overrides` are "KEY=VALUE" strings.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The overrides of `heli sim --params SET --set ...`: `parameters=SET` (a shipped set's name
// as it is, a file made absolute against the current directory, not the scenario's, and
// quoted for YAML), then `overrides`; throws InputError if `overrides` set the plant's
// parameters too.
std::vector<std::string> WithParameterSet(const std::string& set, const std::vector<std::string>& overrides);

// The `excitation:` section of a YAML file (runtime/simulation/excitation.h), after the overrides:
// a scenario's, or that of a file holding only that section; nothing else of the file is
// read.  Errors as for LoadScenario.
ExcitationOptions LoadExcitationFile(const std::string& path, const std::vector<std::string>& overrides = {});

// Flies `controller` through the scenario as written: its plant, reference, wind,
// initial state and simulation options.
SimulationResult SimulateScenario(const Scenario& scenario, const Controller& controller,
                                  FlightRecorder* recorder = nullptr);

// Builds the scenario's controller, or controller `name` when non-empty, with its gains
// from controller.gains.<name>.
std::unique_ptr<Controller> MakeScenarioController(const Scenario& scenario, const std::string& name = "");

// The gains of controller `name` in the scenario (controller.gains.<name>; none given:
// empty gains, which a controller needing gains reports), a copy.
ControllerGains ScenarioControllerGains(const Scenario& scenario, const std::string& name);

// What a controller of `scenario` is built with: its control period, input limit, design
// model and derivative source.
ControllerContext ScenarioControllerContext(const Scenario& scenario);

// Controller `name` built for the scenario with `gains` instead of its own.
std::unique_ptr<Controller> MakeScenarioController(const Scenario& scenario, const std::string& name,
                                                   const ControllerGains& gains);

}  // namespace heli
