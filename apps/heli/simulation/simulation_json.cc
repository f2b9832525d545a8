#include "apps/heli/simulation/simulation_json.h"

#include <cstdio>

#include "runtime/common/text.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/simulation/oscillation.h"

namespace heli {
namespace cli {
namespace {

// The end of the window the metrics were taken over: the requested end, or the last
// sample in the window when the run diverged earlier.
double EvaluatedWindowEnd(const Scenario& scenario, const SimulationResult& result) {
  return result.diverged ? result.metrics.window_end_s : scenario.simulation.metrics_end_s;
}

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
  } else {
    out["rms_estimation_error"] = nullptr;
    out["max_estimation_error"] = nullptr;
    out["estimator_updates"] = nullptr;
  }
  out["wall_time_s"] = result.wall_time_s;
  out["real_time_factor"] = result.wall_time_s > 0.0 ? result.simulated_s / result.wall_time_s : 0.0;
  out["overrides"] = scenario.overrides;
  return out;
}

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
  }
}

}  // namespace cli
}  // namespace heli
