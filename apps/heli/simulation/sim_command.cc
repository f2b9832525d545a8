// heli sim SCENARIO.yaml [--controller NAME] [--params SET] [--log FILE.csv] [--summary FILE.json]
//          [--set KEY=VALUE ...]
// Runs one scenario; prints the tracking summary; writes the flight log and the JSON
// summary atomically.  A diverged run still writes both, then exits with status 3.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "apps/heli/simulation/run_summary.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"
#include "runtime/model/parameter_set.h"
#include "runtime/scenario/scenario.h"
#include "runtime/scenario/simulation_summary.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace cli {
namespace {

struct SimArgs {
  std::string scenario;
  std::string controller;
  std::string params;
  std::string log;
  std::string summary;
  std::vector<std::string> overrides;
};

std::vector<std::string> Overrides(const SimArgs& args) {
  return args.params.empty() ? args.overrides : WithParameterSet(args.params, args.overrides);
}

void Run(const SimArgs& args) {
  // Everything that can be wrong with the input is checked before any output is opened.
  const Scenario scenario = LoadScenario(args.scenario, Overrides(args));
  const std::unique_ptr<Controller> controller = MakeScenarioController(scenario, args.controller);
  // Both outputs are declared (as temporary files) before the run and committed together
  // after it: either both are written or neither.
  std::vector<std::string> inputs = {args.scenario};
  if (!args.params.empty()) inputs.push_back(args.params);
  CommandOutputs output_files(inputs);
  std::ostream* log_file = output_files.File("--log", args.log);
  std::ostream* summary_file = output_files.File("--summary", args.summary);
  std::unique_ptr<CsvFlightRecorder> recorder;
  if (log_file) {
    recorder = std::make_unique<CsvFlightRecorder>(log_file, FlightLogColumns(*controller, scenario.simulation),
                                                   FlightLogMetadata(scenario, *controller));
  }
  const SimulationResult result = SimulateScenario(scenario, *controller, recorder.get());
  const auto summary = SimulationSummaryJson(scenario, controller->name(), result);
  if (summary_file) *summary_file << JsonText(summary, 2) << "\n";
  output_files.Commit();

  PrintRunSummary(scenario, controller->name(), result);
  if (result.diverged) {
    throw NumericalError("simulation diverged at t = " + std::to_string(result.divergence_time_s) +
                         " s: " + result.divergence_cause);
  }
}

}  // namespace

void AddSimCommand(CLI::App& app) {
  auto* command = app.add_subcommand("sim", "Run a scenario in closed loop; write a flight log and a summary");
  auto args = std::make_shared<SimArgs>();
  command->add_option("scenario", args->scenario, "scenario file (YAML, docs/scenarios.md)")->required();
  command->add_option("--controller", args->controller, "controller to fly (default: the scenario's)");
  command->add_option("--params", args->params,
                      "the plant's parameter set: a name in params/ or a YAML file (relative to the current "
                      "directory), e.g. one written by heli identify --params-out; the same as --set "
                      "parameters=SET (the design model follows unless the scenario sets "
                      "controller.design_parameters)");
  command->add_option("--log", args->log, "write the flight log (CSV, one row per control step)");
  command->add_option("--summary", args->summary, "write the summary (JSON)");
  command->add_option("--set", args->overrides, "override a scenario field: KEY=VALUE (dotted key), repeatable");
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
