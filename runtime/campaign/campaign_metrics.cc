#include "runtime/campaign/campaign_metrics.h"

#include <limits>

namespace heli {
namespace {

std::vector<std::string> BuildNames() {
  std::vector<std::string> names = {"simulated_s",          "rms_position_error_m", "max_position_error_m",
                                    "rms_altitude_error_m", "max_altitude_error_m", "rms_yaw_error_rad",
                                    "max_yaw_error_rad",    "rms_control_error_m",  "max_control_error_m"};
  for (const auto& input : plant::input::kInfo) names.push_back(std::string("rms_input_rate_per_s.") + input.name);
  names.push_back("saturated_fraction");
  for (const auto& input : plant::input::kInfo) {
    names.push_back(std::string("saturated_fraction_by_input.") + input.name);
  }
  for (const char* kind : {"rms_estimation_error.", "max_estimation_error."}) {
    for (const char* what : {"position_m", "velocity_mps", "attitude_rad"}) names.push_back(std::string(kind) + what);
  }
  names.push_back("estimator_updates.accepted");
  names.push_back("estimator_updates.rejected");
  // Oscillations (runtime/simulation/oscillation.h): each input's dominant oscillation and
  // whether some input oscillates (1) or not (0), so that a campaign can count them and fail
  // on them (failure: {oscillating: 0.5}).
  for (const char* figure : {"oscillation_frequency_hz.", "oscillation_amplitude.", "oscillation_damping_ratio."}) {
    for (const auto& input : plant::input::kInfo) names.push_back(std::string(figure) + input.name);
  }
  names.push_back("oscillating");
  return names;
}

}  // namespace

const std::vector<std::string>& CampaignMetricNames() {
  static const std::vector<std::string> names = BuildNames();
  return names;
}

std::vector<double> CampaignMetrics(const SimulationResult& result) {
  const TrackingMetrics& m = result.metrics;
  std::vector<double> values = {result.simulated_s,     m.rms_position_error_m, m.max_position_error_m,
                                m.rms_altitude_error_m, m.max_altitude_error_m, m.rms_yaw_error_rad,
                                m.max_yaw_error_rad,    m.rms_control_error_m,  m.max_control_error_m};
  values.insert(values.end(), m.rms_input_rate_per_s.begin(), m.rms_input_rate_per_s.end());
  values.push_back(result.saturated_fraction);
  values.insert(values.end(), result.saturated_fraction_by_input.begin(), result.saturated_fraction_by_input.end());
  if (result.estimation) {
    const EstimationErrorMetrics& e = *result.estimation;
    values.insert(values.end(), {e.rms_position_m, e.rms_velocity_mps, e.rms_attitude_rad, e.max_position_m,
                                 e.max_velocity_mps, e.max_attitude_rad, static_cast<double>(e.updates_accepted),
                                 static_cast<double>(e.updates_rejected)});
  } else {
    values.insert(values.end(), 8, std::numeric_limits<double>::quiet_NaN());
  }
  for (const OscillationFigures& f : m.oscillation) values.push_back(f.frequency_hz);
  for (const OscillationFigures& f : m.oscillation) values.push_back(f.amplitude);
  for (const OscillationFigures& f : m.oscillation) values.push_back(f.damping_ratio);
  values.push_back(m.any_oscillation() ? 1.0 : 0.0);
  return values;
}

int FindCampaignMetric(const std::string& name) {
  const std::vector<std::string>& names = CampaignMetricNames();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace heli
