// heli tune-pid SCENARIO.yaml [--set KEY=VALUE ...] [--evaluations N] [--out GAINS.yaml]
// Tunes the PID baseline on a scenario, starting from the scenario's PID gains
// (runtime/pid_tuning.h; docs/pid-baseline.md), and writes the tuned gains file.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "runtime/atomic_file.h"
#include "runtime/errors.h"
#include "runtime/pid_tuning.h"
#include "runtime/scenario.h"

namespace heli {
namespace cli {
namespace {

struct TuneArgs {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string out;
  PidTuningOptions options;
};

void Run(const TuneArgs& args) {
  const Scenario scenario = LoadScenario(args.scenario, args.overrides);
  const std::unique_ptr<Controller> controller = MakeScenarioController(scenario, "pid");
  const PidGains start = static_cast<const PidController&>(*controller).gains();
  std::fprintf(stderr, "tuning the PID on %s (%d evaluations at most)...\n", scenario.name.c_str(),
               args.options.max_evaluations);
  const PidTuningResult r = TunePid(scenario, start, args.options);
  const TrackingMetrics& m = r.tuned_run.metrics;
  std::printf("cost %.6f -> %.6f in %d simulations\n", r.start_cost, r.tuned_cost, r.evaluations);
  std::printf(
      "tuned: position rms %.4f m (max %.4f m), yaw rms %.4f rad (max %.4f rad), input rate rms %.4f 1/s, "
      "saturated %.2f %%\n",
      m.rms_position_error_m, m.max_position_error_m, m.rms_yaw_error_rad, m.max_yaw_error_rad, r.tuned_input_rate_rms,
      100.0 * r.tuned_run.saturated_fraction);
  std::string command = "heli tune-pid " + args.scenario;
  for (const auto& o : args.overrides) command += " --set '" + o + "'";
  command += " --evaluations " + std::to_string(args.options.max_evaluations);
  command += " --input-rate-weight " + std::to_string(args.options.input_rate_weight_s).substr(0, 4);
  command += " --gain-range " + std::to_string(args.options.gain_range).substr(0, 5);
  const std::string text = PidGainsYaml(
      r.tuned, {"PID baseline gains (normalised input per SI error), tuned once and frozen.", "Produced by: " + command,
                "Method: Nelder-Mead on log-gains, cost = rms position error [m] + " +
                    std::to_string(args.options.yaw_weight_m_per_rad).substr(0, 4) + " x rms yaw error [rad] + " +
                    std::to_string(args.options.input_rate_weight_s).substr(0, 4) +
                    " x rms input rate [1/s] (docs/pid-baseline.md).",
                "Cost " + std::to_string(r.start_cost) + " -> " + std::to_string(r.tuned_cost) + " in " +
                    std::to_string(r.evaluations) + " simulations."});
  if (!args.out.empty()) {
    WriteFileAtomically(args.out, text);
    std::printf("wrote %s\n", args.out.c_str());
  } else {
    std::printf("%s", text.c_str());
  }
  if (r.tuned_run.diverged) throw NumericalError("the tuned PID diverges: " + r.tuned_run.divergence_cause);
}

}  // namespace

void AddTunePidCommand(CLI::App& app) {
  auto* command = app.add_subcommand("tune-pid", "Tune the PID baseline on a scenario (Nelder-Mead)");
  auto args = std::make_shared<TuneArgs>();
  command->add_option("scenario", args->scenario, "scenario file (YAML)")->required();
  command->add_option("--set", args->overrides, "override a scenario field: KEY=VALUE, repeatable");
  command->add_option("--evaluations", args->options.max_evaluations, "simulations at most")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--input-rate-weight", args->options.input_rate_weight_s,
                   "weight of the rms input rate in the cost [s]")
      ->capture_default_str();
  command
      ->add_option("--gain-range", args->options.gain_range,
                   "each gain group stays within [1/range, range] x its start value")
      ->capture_default_str();
  command->add_option("--out", args->out, "write the tuned gains file (YAML)");
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
