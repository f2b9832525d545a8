// The summary of one simulation as JSON, shared by `heli sim` and `heli gust-sweep`, and
// the one-line console summary of a run.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "runtime/scenario/scenario.h"
#include "runtime/simulation/simulator.h"

namespace heli {
namespace cli {

// Keys (docs/cli.md lists them with units): scenario, scenario_file, controller,
// derivatives, parameter_set, plant_parameters {name: value}, design_parameter_set, design_parameter_scale {name:
// factor}, duration_s, simulated_s, diverged, divergence_time_s (null if not), divergence_cause, metrics_window
// {start_s, end_s, requested_end_s, description}, samples, rms_position_error_m, max_position_error_m,
// rms_altitude_error_m, max_altitude_error_m, rms_yaw_error_rad, max_yaw_error_rad, rms_control_error_m,
// max_control_error_m, rms_input_rate_per_s (4, input order), saturated_fraction, saturated_fraction_by_input (4,
// input order), oscillation_frequency_hz, oscillation_amplitude, oscillation_damping_ratio,
// oscillation_variance_share, oscillation_window_start_s, oscillatory_windows (4 each, input order),
// oscillation_windows, oscillation_excess, oscillating, oscillating_inputs, excitation, inputs (the input
// names, in that order), estimator (truth, ekf), sensors (the enabled ones: imu, gnss, baro,
// heading), rms_estimation_error and max_estimation_error {position_m, velocity_mps,
// attitude_rad} and estimator_updates {accepted, rejected} (null without sensors),
// wall_time_s, real_time_factor, overrides.
nlohmann::ordered_json SimulationSummaryJson(const Scenario& scenario, const std::string& controller,
                                             const SimulationResult& result);

// "simulation_1 with backstepping (analytic derivatives)".
std::string RunLabel(const Scenario& scenario, const std::string& controller);

// Prints the run's label, speed and metrics (the window as actually evaluated, which ends
// at the divergence of a diverged run), saturation and input rates by input.
void PrintRunSummary(const Scenario& scenario, const std::string& controller, const SimulationResult& result);

}  // namespace cli
}  // namespace heli
