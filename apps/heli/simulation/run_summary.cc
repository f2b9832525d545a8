#include "apps/heli/simulation/run_summary.h"

#include <cstdio>

#include "runtime/common/text.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/simulation_summary.h"
#include "runtime/simulation/limit_cycle.h"

namespace heli {
namespace cli {
std::string RunLabel(const Scenario& scenario, const std::string& controller) {
  std::string label = scenario.name + " with " + controller;
  if (UsesDerivativeSource(controller)) {
    label += std::string(" (") + DerivativeSourceToString(scenario.derivatives) + " derivatives)";
  }
  return label;
}

void PrintRunSummary(const Scenario& scenario, const std::string& controller, const SimulationResult& result) {
  const TrackingMetrics& m = result.metrics;
  std::printf("%s: %.2f s simulated in %.3f s (%.0fx real time)%s\n", RunLabel(scenario, controller).c_str(),
              result.simulated_s, result.wall_time_s,
              result.wall_time_s > 0 ? result.simulated_s / result.wall_time_s : 0.0,
              result.diverged ? ", DIVERGED" : "");
  std::printf(
      "  window %.2f-%.2f s: position error rms %.4f m, max %.4f m; altitude rms %.4f m; "
      "yaw rms %.4f rad, max %.4f rad; saturated %.1f %% of samples\n",
      scenario.simulation.metrics_start_s, EvaluatedWindowEnd(scenario, result), m.rms_position_error_m,
      m.max_position_error_m, m.rms_altitude_error_m, m.rms_yaw_error_rad, m.max_yaw_error_rad,
      100.0 * result.saturated_fraction);
  std::printf("  by input (");
  for (int i = 0; i < kNumInputs; ++i) std::printf("%s%s", i ? ", " : "", plant::input::kInfo[i].name);
  std::printf("): saturated");
  for (int i = 0; i < kNumInputs; ++i) std::printf(" %.1f", 100.0 * result.saturated_fraction_by_input[i]);
  std::printf(" %%; rms rate");
  for (int i = 0; i < kNumInputs; ++i) std::printf(" %.3g", m.rms_input_rate_per_s[i]);
  std::printf(" 1/s; reversals, worst 5 s");
  for (int i = 0; i < kNumInputs; ++i) std::printf(" %.2g", m.max_input_reversal_rate_hz[i]);
  std::printf(" 1/s\n");
  if (m.any_limit_cycle()) {
    std::printf("  LIMIT CYCLE on");
    for (const std::string& name : m.limit_cycle_inputs()) std::printf(" %s", name.c_str());
    std::printf(" (>= %.3g reversals of >= %.3g per second in a %.3g s block)\n", LimitCycleCriterion{}.rate_hz,
                LimitCycleCriterion{}.amplitude, LimitCycleCriterion{}.block_s);
  }
  const ExcitationOptions& excitation = scenario.simulation.excitation;
  if (excitation.active()) {
    std::printf("  excitation %s on %s until %.2f s (counted in the saturation)%s\n",
                ExcitationModeToString(excitation.mode).c_str(), JoinNames(excitation.excited_inputs()).c_str(),
                excitation.end_s(),
                excitation.mode == ExcitationMode::kOpenLoop ? "; the controller is disconnected" : "");
  }
  if (result.estimation) {
    const EstimationErrorMetrics& e = *result.estimation;
    std::printf(
        "  controller reads the %s; estimate error rms: position %.3f m, velocity %.3f m/s, attitude %.4f rad "
        "(max %.3f m, %.3f m/s, %.4f rad); updates accepted %ld, rejected %ld\n",
        scenario.simulation.estimation.type == EstimatorType::kEkf ? "EKF estimate" : "truth", e.rms_position_m,
        e.rms_velocity_mps, e.rms_attitude_rad, e.max_position_m, e.max_velocity_mps, e.max_attitude_rad,
        e.updates_accepted, e.updates_rejected);
  }
}

}  // namespace cli
}  // namespace heli
