#include "apps/heli/simulation/run_summary.h"

#include <cstdio>
#include <string>

#include "flight/status.h"
#include "runtime/common/text.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/simulation_summary.h"
#include "runtime/simulation/oscillation.h"

namespace heli {
namespace cli {

std::string RunLabel(const Scenario& scenario, const std::string& controller) {
  std::string label = scenario.name + " with " + controller;
  if (UsesDerivativeSource(controller)) {
    label += std::string(" (") + DerivativeSourceToString(scenario.derivatives) + " derivatives)";
  }
  return label;
}

namespace {

// The dominant oscillation of every input, and the oscillating ones.
void PrintOscillation(const TrackingMetrics& m) {
  const OscillationCriterion c;
  std::printf("  dominant oscillation, worst of %d windows of %.3g s:", m.oscillation[0].windows, c.window_s);
  for (int i = 0; i < kNumInputs; ++i) {
    const OscillationFigures& f = m.oscillation[i];
    std::printf("%s %s ", i ? ";" : "", plant::input::kInfo[i].name);
    if (f.frequency_hz > 0.0) {
      std::printf("%.2f Hz amplitude %.2f damping %.2f", f.frequency_hz, f.amplitude, f.damping_ratio);
    } else {
      std::printf("none");
    }
    std::printf(" (%d oscillatory)", f.oscillatory_windows);
  }
  std::printf("\n");
  if (m.any_oscillation()) {
    std::printf(
        "  OSCILLATION on %s (amplitude >= %.3g and damping ratio <= %.3g, at least %.3g of the variance, %d "
        "swings of the autocorrelation, in >= %d windows)\n",
        JoinNames(m.oscillating_inputs()).c_str(), c.min_amplitude, c.max_damping_ratio, c.min_variance_share,
        c.min_swings, c.min_windows);
  }
}

}  // namespace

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
  std::printf(" 1/s\n");
  PrintOscillation(m);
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
    std::printf(
        "  position: tracking (truth - reference) rms %.4f m; control (estimate - reference) rms %.4f m, max %.4f m; "
        "estimation (truth - estimate) rms %.4f m\n",
        m.rms_position_error_m, m.rms_control_error_m, m.max_control_error_m, e.rms_position_m);
    std::string flags;
    for (int bit = 0; bit < flight::kNumHealthFlags; ++bit) {
      const long n = e.flag_samples[static_cast<size_t>(bit)];
      if (n > 0)
        flags += std::string(flags.empty() ? "" : ", ") + flight::HealthFlagName(bit) + " " + std::to_string(n);
    }
    std::printf("  estimator health (samples flagged): %s; resets %d; max position error dead reckoning %.3f m\n",
                flags.empty() ? "none" : flags.c_str(), e.resets, e.max_dead_reckoning_position_m);
  }
}

}  // namespace cli
}  // namespace heli
