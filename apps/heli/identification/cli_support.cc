#include "apps/heli/identification/cli_support.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "identification/pipeline/identify.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"

namespace heli {
namespace cli {
namespace {

bool ParseNumber(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(*value);
}

std::string Value(double v, int precision) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
  return buffer;
}

// A validator accepting a finite number for which `accept` holds; the message says it
// must be `what`; --help shows `label`.
template <typename Accept>
CLI::Validator NumberValidator(const std::string& what, const std::string& label, const Accept& accept) {
  return CLI::Validator(
      [what, accept](std::string& text) {
        double value = 0.0;
        if (ParseNumber(text, &value) && accept(value)) return std::string();
        return "'" + text + "' is not a number " + what;
      },
      label);
}

}  // namespace

std::vector<std::string> SplitList(const std::string& text, const std::string& option) {
  std::vector<std::string> items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    if (item.empty()) throw InputError(option + " " + text + ": empty item in the comma-separated list");
    items.push_back(item);
  }
  if (!text.empty() && text.back() == ',') throw InputError(option + " " + text + ": trailing comma");
  return items;
}

std::pair<std::string, double> ParseNamedValue(const std::string& text, const std::string& option) {
  const size_t eq = text.find('=');
  double value = 0.0;
  if (eq == std::string::npos || eq == 0 || !ParseNumber(text.substr(eq + 1), &value)) {
    throw InputError(option + " " + text + ": expected NAME=NUMBER");
  }
  return {text.substr(0, eq), value};
}

void ParseNamedPair(const std::string& text, const std::string& option, std::string* name, double* a, double* b) {
  const size_t eq = text.find('=');
  const size_t colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos ||
      !ParseNumber(text.substr(eq + 1, colon - eq - 1), a) || !ParseNumber(text.substr(colon + 1), b)) {
    throw InputError(option + " " + text + ": expected NAME=A:B with two numbers");
  }
  *name = text.substr(0, eq);
}

ident::FreeParameter* FindFree(std::vector<ident::FreeParameter>* free, const std::string& name,
                               const std::string& option) {
  for (ident::FreeParameter& p : *free) {
    if (p.name == name) return &p;
  }
  throw InputError(option + ": '" + name + "' is not among the estimated parameters (--params)");
}

std::vector<ident::FreeParameter> ParseFreeParameters(const std::string& params, const std::vector<std::string>& bounds,
                                                      const std::vector<std::string>& priors) {
  std::vector<ident::FreeParameter> free;
  for (const std::string& name : SplitList(params, "--params")) {
    ident::FreeParameter p;
    p.name = name;
    free.push_back(p);
  }
  for (const std::string& b : bounds) {
    std::string name;
    double lo = 0.0, hi = 0.0;
    ParseNamedPair(b, "--bound", &name, &lo, &hi);
    ident::FreeParameter* p = FindFree(&free, name, "--bound");
    p->lower = lo;
    p->upper = hi;
  }
  for (const std::string& text : priors) {
    std::string name;
    double mean = 0.0, std = 0.0;
    ParseNamedPair(text, "--prior", &name, &mean, &std);
    FindFree(&free, name, "--prior")->prior = ident::Prior{mean, std};
  }
  return free;
}

ident::TimeWindow ParseWindow(const std::string& text) {
  const size_t colon = text.find(':');
  ident::TimeWindow w;
  if (colon == std::string::npos || !ParseNumber(text.substr(0, colon), &w.begin_s) ||
      !ParseNumber(text.substr(colon + 1), &w.end_s) || !(w.begin_s < w.end_s)) {
    throw InputError("--window " + text + ": expected BEGIN:END in seconds with BEGIN < END");
  }
  return w;
}

std::string ParseLoss(const std::string& text, ident::LossKind* kind, double* scale) {
  const size_t colon = text.find(':');
  const std::string name = text.substr(0, colon);
  double value = 1.0;
  if (colon != std::string::npos && !(ParseNumber(text.substr(colon + 1), &value) && value > 0.0)) {
    return "'" + text + "': the scale after ':' must be a positive number";
  }
  if (!ident::StringToLossKind(name, kind)) {
    return "'" + text + "': expected " + JoinNames(ident::AllNames(ident::LossKindToString)) + " (optionally :scale)";
  }
  *scale = value;
  return "";
}

std::string LossText(ident::LossKind kind, double scale) {
  return ident::LossKindToString(kind) + (scale == 1.0 ? std::string() : ":" + FormatNumber(scale));
}

CLI::Validator Positive() {
  return NumberValidator("> 0", "POSITIVE", [](double v) { return v > 0.0; });
}

CLI::Validator NonNegative() {
  return NumberValidator(">= 0", "NONNEGATIVE", [](double v) { return v >= 0.0; });
}

CLI::Validator AtLeast(double min) {
  return NumberValidator(">= " + FormatNumber(min, 17), "AT_LEAST_" + FormatNumber(min, 17),
                         [min](double v) { return v >= min; });
}

CLI::Validator InRange(double lo, double hi) {
  const std::string range = "[" + FormatNumber(lo, 17) + ", " + FormatNumber(hi, 17) + "]";
  return NumberValidator("in " + range, "IN " + range, [lo, hi](double v) { return v >= lo && v <= hi; });
}

CLI::Validator LossValidator() {
  return CLI::Validator(
      [](std::string& text) {
        ident::LossKind kind;
        double scale;
        return ParseLoss(text, &kind, &scale);
      },
      "NAME[:SCALE]");
}

void AddModelSetupOptions(CLI::App& command, ModelSetupArgs* args) {
  command.add_option("--simulate", args->simulate,
                     "simulated states: a preset (rates_flapping, roll, pitch, yaw, heave, full) or NAME,...; "
                     "other states come from the log (default: every state that affects an output)");
  command.add_option("--outputs", args->outputs, "compared outputs NAME,... (default: simulated states in the log)");
  command.add_option("--assume", args->assume, "hold states at constants instead of the log: NAME=VALUE,...");
  command.add_option("--initial-state", args->initial_states, "start guess NAME=VALUE of an unlogged simulated state");
}

void ApplyModelSetup(const ModelSetupArgs& args, const std::string& model_name, ident::OutputErrorOptions* fit) {
  if (!args.simulate.empty()) {
    const std::unique_ptr<ident::IdentModel> model = ident::MakeIdentModel(model_name);
    fit->simulated_states = ident::SimulationPreset(*model, args.simulate);
    if (fit->simulated_states.empty()) fit->simulated_states = SplitList(args.simulate, "--simulate");
  }
  if (!args.outputs.empty()) fit->outputs = SplitList(args.outputs, "--outputs");
  if (!args.assume.empty()) {
    for (const std::string& a : SplitList(args.assume, "--assume")) {
      fit->assumed_states.push_back(ParseNamedValue(a, "--assume"));
    }
  }
  for (const std::string& s : args.initial_states) fit->initial_states.push_back(ParseNamedValue(s, "--initial-state"));
}

void AddInputInterpolationOptions(CLI::App& command, ident::InputInterpolation* interpolation) {
  AddEnumOption(command, "--input-interpolation", interpolation,
                "inputs between samples: held (a simulator's or autopilot's commands) or cubic (sampled smooth "
                "inputs); auto: as the mapping declares, else detected from the log",
                ident::InputInterpolationToString, ident::StringToInputInterpolation);
  command.add_flag_callback(
      "--hold-inputs", [interpolation] { *interpolation = ident::InputInterpolation::kHold; },
      "zero-order-hold inputs (--input-interpolation hold)");
}

void PrintOutputs(const std::vector<ident::OutputFit>& outputs) {
  std::printf("\n%-18s %12s %9s %8s %11s %6s %9s\n", "output", "RMS", "VAF %", "Theil U", "noise std", "white",
              "lag-1 r");
  for (const ident::OutputFit& o : outputs) {
    const bool tested = o.whiteness.lags > 0;  // not in a validation (no uncertainty)
    std::printf("%-18s %12s %9s %8s %11s %6s %9s  %s\n", o.name.c_str(), Value(o.rms, 4).c_str(),
                Value(o.vaf_percent, 4).c_str(), Value(o.theil_u, 3).c_str(), Value(o.noise_std, 3).c_str(),
                tested ? (o.whiteness.white ? "yes" : "no") : "-",
                Value(tested ? o.whiteness.lag1_autocorrelation : NAN, 2).c_str(), o.unit.c_str());
  }
}

void PrintValidation(const ident::OutputErrorResult& result, const std::string& what) {
  const bool acceptable = ident::PredictionAcceptable(result.outputs);
  std::printf("\nValidation on %s (%d segment(s), parameters and delays fixed, initial states fitted): %s\n",
              what.c_str(), static_cast<int>(result.segments.size()),
              acceptable ? "every Theil U within the guideline" : "Theil U ABOVE THE GUIDELINE");
  PrintOutputs(result.outputs);
  std::printf("(Theil U guideline <= %.2g; VAF and RMS of the prediction)\n", ident::kTheilUGuideline);
  for (const std::string& w : result.warnings) std::printf("WARNING: %s\n", w.c_str());
}

void PrintFit(const ident::OutputErrorResult& fit) {
  std::printf("\n%-24s %14s %11s %8s %8s  %-6s %s\n", "unknown", "estimate", "std", "CR %", "I %", "bound", "unit");
  for (const ident::Estimate& e : fit.estimates) {
    const std::string name = ident::EstimateLabel(e);
    std::printf("%-24s %14s %11s %8s %8s  %-6s %s\n", name.c_str(), Value(e.estimate, 7).c_str(),
                Value(e.std, 3).c_str(), Value(e.cr_percent, 3).c_str(), Value(e.insensitivity_percent, 3).c_str(),
                e.at_bound ? "AT" : "", e.unit.c_str());
  }
  std::printf("(std: %s)\n", !fit.uncertainty.available  ? "not available"
                             : fit.uncertainty.corrected ? "corrected for coloured residuals"
                                                         : "Cramer-Rao bound, residuals white");
  PrintOutputs(fit.outputs);
  std::printf("\n%d segments, %d fit(s), %d iterations, %s; cost %.6g -> %.6g (%d residuals)\n",
              static_cast<int>(fit.segments.size()), fit.solver.fits, fit.solver.iterations,
              ceres::TerminationTypeToString(fit.solver.termination), fit.solver.initial_cost, fit.solver.final_cost,
              fit.solver.num_residuals);
  for (const std::string& n : fit.notes) std::printf("note: %s\n", n.c_str());
  for (const std::string& w : fit.warnings) std::printf("WARNING: %s\n", w.c_str());
}

}  // namespace cli
}  // namespace heli
