#include "runtime/scenario/simulation_summary.h"

#include "flight/status.h"
#include "runtime/common/text.h"
#include "runtime/simulation/oscillation.h"

namespace heli {
namespace {

template <typename Array>
nlohmann::ordered_json ByInput(const Array& values) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const double v : values) list.push_back(v);
  return list;
}

// One figure of each input's dominant oscillation, in input order.
template <typename Figure>
nlohmann::ordered_json OscillationByInput(const TrackingMetrics& m, Figure figure) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const OscillationFigures& f : m.oscillation) list.push_back(figure(f));
  return list;
}

// The excitation of the run (null without): its mode and the excited inputs.
nlohmann::ordered_json ExcitationJson(const ExcitationOptions& excitation) {
  if (!excitation.active()) return nullptr;
  return {{"mode", ExcitationModeToString(excitation.mode)},
          {"inputs", excitation.excited_inputs()},
          {"end_s", excitation.end_s()},
          {"description", excitation.mode == ExcitationMode::kOpenLoop
                              ? "open loop: the controller is disconnected, the inputs are the trim plus the "
                                "excitation (the helicopter drifts); saturation and input rates count that sum"
                              : "closed loop: the excitation is added to the controller's saturated command before "
                                "the actuators; saturation and input rates count the sum"}};
}

}  // namespace

double EvaluatedWindowEnd(const Scenario& scenario, const SimulationResult& result) {
  return result.diverged ? result.metrics.window_end_s : scenario.simulation.metrics_end_s;
}

nlohmann::ordered_json SimulationSummaryJson(const Scenario& scenario, const std::string& controller,
                                             const SimulationResult& result) {
  using Json = nlohmann::ordered_json;
  const TrackingMetrics& m = result.metrics;
  Json out;
  out["scenario"] = scenario.name;
  out["scenario_file"] = scenario.path;
  out["controller"] = controller;
  out["derivatives"] = DerivativeSourceToString(scenario.derivatives);
  out["parameter_set"] = scenario.parameters.name;
  Json plant = Json::object();
  for (const auto& [name, value] : scenario.plant_parameters) plant[name] = value;
  out["plant_parameters"] = plant;
  out["design_parameter_set"] = scenario.design_parameters.name;
  Json scale = Json::object();
  for (const auto& [name, factor] : scenario.design_parameter_scale) scale[name] = factor;
  out["design_parameter_scale"] = scale;
  out["duration_s"] = scenario.simulation.duration_s;
  out["simulated_s"] = result.simulated_s;
  out["diverged"] = result.diverged;
  out["divergence_time_s"] = result.diverged ? Json(result.divergence_time_s) : Json(nullptr);
  out["divergence_cause"] = result.divergence_cause;
  out["metrics_window"] = {
      {"start_s", scenario.simulation.metrics_start_s},
      {"end_s", EvaluatedWindowEnd(scenario, result)},
      {"requested_end_s", scenario.simulation.metrics_end_s},
      {"description",
       "errors over control samples with start_s <= t <= end_s (end_s is the divergence's last sample if "
       "the run diverged): position error |P - P_ref| (3-D), altitude error |down - down_ref|, yaw error "
       "|wrap(psi - psi_ref)|, input rates (u_k - u_{k-1})/dt of the applied inputs; saturation over every "
       "sample of the run"}};
  out["samples"] = m.samples;
  out["rms_position_error_m"] = m.rms_position_error_m;
  out["max_position_error_m"] = m.max_position_error_m;
  out["rms_altitude_error_m"] = m.rms_altitude_error_m;
  out["max_altitude_error_m"] = m.max_altitude_error_m;
  out["rms_yaw_error_rad"] = m.rms_yaw_error_rad;
  out["max_yaw_error_rad"] = m.max_yaw_error_rad;
  out["rms_control_error_m"] = m.rms_control_error_m;
  out["max_control_error_m"] = m.max_control_error_m;
  out["rms_input_rate_per_s"] = ByInput(m.rms_input_rate_per_s);
  out["saturated_fraction"] = result.saturated_fraction;
  out["saturated_fraction_by_input"] = ByInput(result.saturated_fraction_by_input);
  out["oscillation_frequency_hz"] = OscillationByInput(m, [](const OscillationFigures& f) { return f.frequency_hz; });
  out["oscillation_amplitude"] = OscillationByInput(m, [](const OscillationFigures& f) { return f.amplitude; });
  out["oscillation_damping_ratio"] = OscillationByInput(m, [](const OscillationFigures& f) { return f.damping_ratio; });
  out["oscillation_variance_share"] =
      OscillationByInput(m, [](const OscillationFigures& f) { return f.variance_share; });
  out["oscillation_window_start_s"] =
      OscillationByInput(m, [](const OscillationFigures& f) { return f.window_start_s; });
  out["oscillatory_windows"] = OscillationByInput(m, [](const OscillationFigures& f) { return f.oscillatory_windows; });
  out["oscillation_windows"] = m.oscillation[0].windows;
  out["oscillation_excess"] = m.oscillation_excess();
  out["oscillating"] = m.any_oscillation();
  out["oscillating_inputs"] = m.oscillating_inputs();
  out["excitation"] = ExcitationJson(scenario.simulation.excitation);
  Json inputs = Json::array();
  for (const auto& v : plant::input::kInfo) inputs.push_back(v.name);
  out["inputs"] = inputs;
  const EstimationOptions& estimation = scenario.simulation.estimation;
  out["estimator"] = EstimatorTypeToString(estimation.type);
  Json sensors = Json::array();
  const SensorOptions& so = estimation.sensors;
  for (const auto& [on, name] : {std::pair<bool, const char*>{so.imu.enabled, "imu"},
                                 {so.gnss.enabled, "gnss"},
                                 {so.baro.enabled, "baro"},
                                 {so.heading.enabled, "heading"}}) {
    if (on) sensors.push_back(name);
  }
  out["sensors"] = sensors;
  if (result.estimation) {
    const EstimationErrorMetrics& e = *result.estimation;
    out["rms_estimation_error"] = {
        {"position_m", e.rms_position_m}, {"velocity_mps", e.rms_velocity_mps}, {"attitude_rad", e.rms_attitude_rad}};
    out["max_estimation_error"] = {
        {"position_m", e.max_position_m}, {"velocity_mps", e.max_velocity_mps}, {"attitude_rad", e.max_attitude_rad}};
    out["estimator_updates"] = {{"accepted", e.updates_accepted}, {"rejected", e.updates_rejected}};
    // Control samples with each health flag set (every flag, 0 included), as a log's
    // est_health_flags column counts them.
    Json flags = Json::object();
    for (int bit = 0; bit < flight::kNumHealthFlags; ++bit) {
      flags[flight::HealthFlagName(bit)] = e.flag_samples[static_cast<size_t>(bit)];
    }
    out["estimator_health"] = {{"flag_samples", flags},
                               {"resets", e.resets},
                               {"max_dead_reckoning_position_error_m", e.max_dead_reckoning_position_m}};
  } else {
    out["rms_estimation_error"] = nullptr;
    out["max_estimation_error"] = nullptr;
    out["estimator_updates"] = nullptr;
    out["estimator_health"] = nullptr;
  }
  out["wall_time_s"] = result.wall_time_s;
  out["real_time_factor"] = result.wall_time_s > 0.0 ? result.simulated_s / result.wall_time_s : 0.0;
  out["overrides"] = scenario.overrides;
  return out;
}

std::vector<std::pair<std::string, std::string>> FlightLogMetadata(const Scenario& scenario,
                                                                   const Controller& controller) {
  std::vector<std::pair<std::string, std::string>> metadata = {
      {"scenario", scenario.name},
      {"scenario_file", scenario.path},
      {"controller", controller.name()},
      {"derivatives", DerivativeSourceToString(scenario.derivatives)},
      {"parameter_set", scenario.parameters.name},
      {"design_parameter_set", scenario.design_parameters.name},
      {"reference", scenario.reference->Describe()}};
  const ExcitationOptions& e = scenario.simulation.excitation;
  if (e.active())
    metadata.emplace_back("excitation", ExcitationModeToString(e.mode) + " on " + JoinNames(e.excited_inputs()));
  return metadata;
}

}  // namespace heli
