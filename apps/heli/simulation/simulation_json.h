// The summary of one simulation as JSON, shared by `heli sim` and `heli gust-sweep`.
#pragma once

#include <nlohmann/json.hpp>

#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace heli {
namespace cli {

// Keys: scenario, controller, duration_s, diverged, divergence_time_s (null if not),
// divergence_cause, metrics_window {start_s, end_s, description}, rms_position_error_m,
// max_position_error_m, rms_altitude_error_m, max_altitude_error_m, rms_yaw_error_rad,
// max_yaw_error_rad, saturated_fraction, wall_time_s, real_time_factor, overrides.
nlohmann::ordered_json SimulationSummaryJson(const Scenario& scenario, const std::string& controller,
                                             const SimulationResult& result);

}  // namespace cli
}  // namespace heli
