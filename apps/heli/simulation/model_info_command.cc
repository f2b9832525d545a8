// heli model-info [--params SET] [--json]: the model's states, inputs, wind components
// and parameters with units (and the values and sources of a parameter set), and the
// generated functions with their operation counts.
#include <cstdio>
#include <iostream>
#include <string>

#include "apps/heli/commands.h"
#include "runtime/io/json_text.h"
#include "runtime/model/model_report.h"

namespace heli {
namespace cli {
namespace {

template <int N>
void PrintVariables(const char* title, const gen::VariableInfo (&info)[N]) {
  std::printf("\n%s (%d)\n", title, N);
  for (int i = 0; i < N; ++i) {
    std::printf("  %2d  %-20s %-7s %s\n", i, info[i].name, info[i].unit, info[i].description);
  }
}

void Run(const std::string& params_name, bool json) {
  const ParameterSet set = LoadParameterSet(params_name);
  if (json) {
    std::cout << JsonText(ModelInfoJson(set), 2) << "\n";
    return;
  }
  std::printf("Model: %s, %s\n", plant::kModelName, plant::kModelDescription);
  std::printf("Derivation: %s\n", plant::kModelSource);
  std::printf("Frames: NED inertial, forward-right-down body, Z-Y-X Euler angles; SI units\n");
  std::printf("Parameter set: %s (%s)\n", set.name.c_str(), set.path.c_str());
  PrintVariables("States", plant::state::kInfo);
  PrintVariables("Inputs", plant::input::kInfo);
  PrintVariables("Wind components", plant::wind::kInfo);
  std::printf("\nParameters (%d)\n", kNumParameters);
  for (int i = 0; i < kNumParameters; ++i) {
    const gen::ParameterInfo& info = plant::parameter::kInfo[i];
    std::printf("  %2d  %-24s %12.6g %-8s %s\n", i, info.name, set.values(i), info.unit, set.sources[i].c_str());
  }
  std::printf("\nGenerated functions (operation counts after common-subexpression elimination)\n");
  for (const gen::FunctionInfo& f : plant::kFunctions) {
    std::printf("  %-30s %7d ops %5d temporaries%s\n", f.name, f.ops, f.temporaries,
                f.cse ? "" : "  (no CSE, benchmark reference)");
  }
}

}  // namespace

void AddModelInfoCommand(CLI::App& app) {
  auto* command =
      app.add_subcommand("model-info", "States, inputs, parameters with units and sources, generated functions");
  auto params = std::make_shared<std::string>(kDefaultParameterSet);
  auto json = std::make_shared<bool>(false);
  command->add_option("--params", *params, "parameter set: a YAML file, or the name of a set in params/")
      ->capture_default_str();
  command->add_flag("--json", *json, "print JSON instead of text");
  command->callback([params, json] { Run(*params, *json); });
}

}  // namespace cli
}  // namespace heli
