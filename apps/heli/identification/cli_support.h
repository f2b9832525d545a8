// Small helpers shared by the identification subcommands: the command-line syntax of lists,
// NAME=VALUE pairs, time windows and the robust loss, CLI11 validators whose messages name
// the value (CLI11 puts the option in front), options bound to the enums of
// identification/types.h, and the table of estimates printed to stdout.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "identification/logs/uniform_log.h"
#include "identification/time_domain/output_error.h"
#include "identification/types.h"

namespace heli {
namespace cli {

// "a,b,c" -> {a, b, c}; empty items are refused.
std::vector<std::string> SplitList(const std::string& text, const std::string& option);

// "name=value" -> (name, value); throws InputError naming the option.
std::pair<std::string, double> ParseNamedValue(const std::string& text, const std::string& option);

// "name=a:b" -> (name, a, b).
void ParseNamedPair(const std::string& text, const std::string& option, std::string* name, double* a, double* b);

// The estimated parameter called `name` in `free`; throws InputError naming `option`
// (--bound, --prior) when it is not among them.
ident::FreeParameter* FindFree(std::vector<ident::FreeParameter>* free, const std::string& name,
                               const std::string& option);

// --params, --bound NAME=LO:HI and --prior NAME=MEAN:STD into free parameters.
std::vector<ident::FreeParameter> ParseFreeParameters(const std::string& params, const std::vector<std::string>& bounds,
                                                      const std::vector<std::string>& priors);

// "t0:t1" (seconds, t0 < t1) of --window; throws InputError.
ident::TimeWindow ParseWindow(const std::string& text);

// "NAME[:SCALE]" of --loss: a loss kind and an optional scale > 0 (default 1).  Returns ""
// or what is wrong with `text`.
std::string ParseLoss(const std::string& text, ident::LossKind* kind, double* scale);
// The --loss text of a kind and scale ("none", "huber:2").
std::string LossText(ident::LossKind kind, double scale);

// Validators for ->check(): a number > 0, >= 0, >= `min`, in [lo, hi]; a --loss text.
CLI::Validator Positive();
CLI::Validator NonNegative();
CLI::Validator AtLeast(double min);
CLI::Validator InRange(double lo, double hi);
CLI::Validator LossValidator();

// An option taking one of the names of an enum (identification/types.h) into `value`;
// --help lists the names and shows the current value of `value` as the default.
template <typename Enum>
CLI::Option* AddEnumOption(CLI::App& command, const std::string& name, Enum* value, const std::string& description,
                           const char* (*to_string)(Enum), bool (*from_string)(const std::string&, Enum*)) {
  return command
      .add_option_function<std::string>(
          name, [value, from_string](const std::string& text) { from_string(text, value); }, description)
      ->check(CLI::IsMember(ident::AllNames(to_string)))
      ->default_str(to_string(*value));
}

// What is simulated and compared, as `heli identify` and `heli validate` take it: --simulate
// (a preset of identify.h or NAME,...), --outputs, --assume NAME=VALUE,..., --initial-state.
struct ModelSetupArgs {
  std::string simulate, outputs, assume;
  std::vector<std::string> initial_states;
};
void AddModelSetupOptions(CLI::App& command, ModelSetupArgs* args);
// Fills the simulated states, outputs, assumed and initial states of `fit` for `model`.
void ApplyModelSetup(const ModelSetupArgs& args, const std::string& model, ident::OutputErrorOptions* fit);

// --input-interpolation auto|hold|cubic and its shorthand --hold-inputs.
void AddInputInterpolationOptions(CLI::App& command, ident::InputInterpolation* interpolation);

// Prints estimates, output fit and warnings as a text table.
void PrintFit(const ident::OutputErrorResult& fit);
// The per-output table: RMS, VAF, Theil's U, noise level, whiteness.
void PrintOutputs(const std::vector<ident::OutputFit>& outputs);
// A validation's figures, `what` naming the data ("held-out data", a log).
void PrintValidation(const ident::OutputErrorResult& result, const std::string& what);

}  // namespace cli
}  // namespace heli
