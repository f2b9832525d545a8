// Scenario files: everything one simulation needs, in YAML (format: docs/scenarios.md).
//
//   name, description, duration_s, parameters (a set name or file), simulation
//   (control period, plant substeps, input limit), envelope (divergence limits),
//   initial_state (trim on the reference and/or explicit states), reference (hover,
//   square, spiral, waypoints stopped at or flown through, figure-eight, CSV samples),
//   events (mass changes), wind (steady, gust, turbulence),
//   controller (name, derivative source, gains per controller), metrics (window).
//
// Loading is strict: an unknown key, a wrong type, a missing field or an impossible
// value is an InputError naming the file, the line and the key.  Overrides "KEY=VALUE"
// (`heli sim --set`) replace any field by its dotted key path before validation, so
// they are checked the same way; an error caused by one names it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "runtime/controller.h"
#include "runtime/parameter_set.h"
#include "runtime/reference_trajectory.h"
#include "runtime/simulator.h"
#include "runtime/wind_field.h"

namespace heli {

struct Scenario {
  std::string path;
  std::string name;
  std::string description;
  std::vector<std::string> overrides;  // as given, "KEY=VALUE"
  ParameterSet parameters;
  SimulationOptions simulation;
  StateVector initial_state = StateVector::Zero();
  std::shared_ptr<const ReferenceTrajectory> reference;
  std::string reference_type;
  WindOptions wind;
  std::string controller_name;
  std::string derivatives = "filter";  // controller.derivatives: filter | analytic
  YAML::Node controller_gains;         // controller.gains (map of controller name -> gains)
};

// Loads and validates a scenario; `overrides` are "KEY=VALUE" strings.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Builds the scenario's controller, or controller `name` when non-empty, with its gains
// from controller.gains.<name>.
std::unique_ptr<Controller> MakeScenarioController(const Scenario& scenario, const std::string& name = "");

}  // namespace heli
