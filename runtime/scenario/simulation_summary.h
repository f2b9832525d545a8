// What one simulation of a scenario reports, shared by `heli sim`, `heli gust-sweep` and the
// Python module: the summary (the JSON of `heli sim --summary`) and the metadata lines of its
// flight log.  One copy, so that every front end reports the same numbers under the same keys.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "runtime/scenario/scenario.h"
#include "runtime/simulation/simulator.h"

namespace heli {

// Keys (docs/cli.md lists them with units): scenario, scenario_file, controller,
// derivatives, parameter_set, plant_parameters {name: value}, design_parameter_set,
// design_parameter_scale {name: factor}, duration_s, simulated_s, diverged,
// divergence_time_s (null if not), divergence_cause, metrics_window {start_s, end_s,
// requested_end_s, description}, samples, rms_position_error_m, max_position_error_m,
// rms_altitude_error_m, max_altitude_error_m, rms_yaw_error_rad, max_yaw_error_rad,
// rms_control_error_m, max_control_error_m, rms_input_rate_per_s (4, input order),
// saturated_fraction, saturated_fraction_by_input (4, input order), oscillation_frequency_hz,
// oscillation_amplitude, oscillation_damping_ratio, oscillation_variance_share,
// oscillation_window_start_s, oscillatory_windows (4 each, input order), oscillation_windows,
// oscillation_excess, oscillating, oscillating_inputs, excitation, inputs (the input names,
// in that order), estimator (truth, ekf), sensors (the enabled ones: imu, gnss, baro,
// heading), rms_estimation_error and max_estimation_error {position_m, velocity_mps,
// attitude_rad} and estimator_updates {accepted, rejected} (null without sensors),
// wall_time_s, real_time_factor, overrides.
nlohmann::ordered_json SimulationSummaryJson(const Scenario& scenario, const std::string& controller,
                                             const SimulationResult& result);

// The end of the window the metrics were taken over: the requested end, or the last sample
// in the window when the run diverged earlier [s].
double EvaluatedWindowEnd(const Scenario& scenario, const SimulationResult& result);

// The `# key: value` lines of a flight log of `scenario` flown by `controller`
// (docs/log-format.md): scenario, scenario_file, controller, derivatives, parameter_set,
// design_parameter_set, reference, and excitation when the scenario excites its inputs.
std::vector<std::pair<std::string, std::string>> FlightLogMetadata(const Scenario& scenario,
                                                                   const Controller& controller);

}  // namespace heli
