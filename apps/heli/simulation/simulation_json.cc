#include "apps/heli/simulation/simulation_json.h"

namespace heli {
namespace cli {

nlohmann::ordered_json SimulationSummaryJson(const Scenario& scenario, const std::string& controller,
                                             const SimulationResult& result) {
  using Json = nlohmann::ordered_json;
  const TrackingMetrics& m = result.metrics;
  Json out;
  out["scenario"] = scenario.name;
  out["scenario_file"] = scenario.path;
  out["controller"] = controller;
  out["derivatives"] = scenario.derivatives;
  out["parameter_set"] = scenario.parameters.name;
  out["duration_s"] = scenario.simulation.duration_s;
  out["simulated_s"] = result.simulated_s;
  out["diverged"] = result.diverged;
  out["divergence_time_s"] = result.diverged ? Json(result.divergence_time_s) : Json(nullptr);
  out["divergence_cause"] = result.divergence_cause;
  out["metrics_window"] = {
      {"start_s", scenario.simulation.metrics_start_s},
      {"end_s", scenario.simulation.metrics_end_s},
      {"description",
       "errors over control samples with start_s <= t <= end_s (until divergence, if any): position "
       "error |P - P_ref| (3-D), altitude error |down - down_ref|, yaw error |wrap(psi - psi_ref)|"}};
  out["samples"] = m.samples;
  out["rms_position_error_m"] = m.rms_position_error_m;
  out["max_position_error_m"] = m.max_position_error_m;
  out["rms_altitude_error_m"] = m.rms_altitude_error_m;
  out["max_altitude_error_m"] = m.max_altitude_error_m;
  out["rms_yaw_error_rad"] = m.rms_yaw_error_rad;
  out["max_yaw_error_rad"] = m.max_yaw_error_rad;
  out["saturated_fraction"] = result.saturated_fraction;
  out["wall_time_s"] = result.wall_time_s;
  out["real_time_factor"] = result.wall_time_s > 0.0 ? result.simulated_s / result.wall_time_s : 0.0;
  out["overrides"] = scenario.overrides;
  return out;
}

}  // namespace cli
}  // namespace heli
