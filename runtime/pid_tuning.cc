#include "runtime/pid_tuning.h"

#include <cmath>
#include <sstream>

#include "runtime/flight_log_writer.h"
#include "runtime/nelder_mead.h"

namespace heli {
namespace {

// Accumulates the rms rate of change of the applied inputs over the metrics window.
class InputRateRecorder : public FlightRecorder {
 public:
  InputRateRecorder(const std::vector<LogChannel>& columns, double dt, double start_s, double end_s)
      : dt_(dt), start_s_(start_s), end_s_(end_s) {
    for (size_t i = 0; i < columns.size(); ++i) {
      if (columns[i].name == plant::input::kInfo[0].name) first_input_ = static_cast<int>(i);
    }
  }
  void Record(const std::vector<double>& row) override {
    const double t = row[0];
    if (have_previous_ && t >= start_s_ && t <= end_s_) {
      for (int i = 0; i < kNumInputs; ++i) {
        const double rate = (row[first_input_ + i] - previous_(i)) / dt_;
        sum_ += rate * rate;
      }
      ++count_;
    }
    for (int i = 0; i < kNumInputs; ++i) previous_(i) = row[first_input_ + i];
    have_previous_ = true;
  }
  double Rms() const { return count_ > 0 ? std::sqrt(sum_ / (count_ * kNumInputs)) : 0.0; }

 private:
  double dt_, start_s_, end_s_;
  int first_input_ = 0;
  bool have_previous_ = false;
  InputVector previous_ = InputVector::Zero();
  double sum_ = 0.0;
  long count_ = 0;
};

// The tuned gain groups.  Gains in a group share one scale factor: the horizontal
// outer loop is the same along x and y, and roll and pitch attitude damping are the same
// (the start gains are symmetric, so they stay so).  Tying them is how the four loops are
// tuned in practice, and it matters here: with the nose along each leg, a square barely
// excites body-lateral motion, so free lateral gains would go unobserved.
std::vector<std::vector<double PidGains::*>> TunedGroups() {
  return {{&PidGains::kp_z},
          {&PidGains::ki_z},
          {&PidGains::kd_z},
          {&PidGains::kp_x, &PidGains::kp_y},
          {&PidGains::ki_x, &PidGains::ki_y},
          {&PidGains::kd_x, &PidGains::kd_y},
          {&PidGains::k_pitch, &PidGains::k_roll},
          {&PidGains::k_pitch_rate, &PidGains::k_roll_rate},
          {&PidGains::kp_yaw},
          {&PidGains::ki_yaw},
          {&PidGains::kd_yaw}};
}

}  // namespace

double PidTuningCost(const Scenario& scenario, const PidGains& gains, const PidTuningOptions& options,
                     SimulationResult* run, double* input_rate_rms) {
  const PidController controller(gains, scenario.simulation.input_limit);
  InputRateRecorder rates(FlightLogColumns(controller), scenario.simulation.control_period_s,
                          scenario.simulation.metrics_start_s, scenario.simulation.metrics_end_s);
  const SimulationResult result = SimulateScenario(scenario, controller, &rates);
  if (run != nullptr) *run = result;
  if (input_rate_rms != nullptr) *input_rate_rms = rates.Rms();
  double cost = result.metrics.rms_position_error_m + options.yaw_weight_m_per_rad * result.metrics.rms_yaw_error_rad +
                options.input_rate_weight_s * rates.Rms();
  if (result.diverged) {
    // Worse the earlier it fails, and always worse than any run that does not.
    return 1e3 + (scenario.simulation.duration_s - result.divergence_time_s);
  }
  if (result.saturated_fraction > options.max_saturated_fraction) {
    cost += 100.0 * (result.saturated_fraction - options.max_saturated_fraction);
  }
  // Margins: the same flight with the loop gains scaled, and with an extra input delay.
  PidGains scaled = gains;
  for (const PidGainField& f : PidGainFields()) {
    if (f.member != &PidGains::collective_trim) scaled.*f.member *= options.gain_margin_factor;
  }
  const PidController high_gain(scaled, scenario.simulation.input_limit);
  SimulationOptions delayed = scenario.simulation;
  delayed.input_delay_s += options.delay_margin_s;
  const bool gain_margin_met = !SimulateScenario(scenario, high_gain).diverged;
  const bool delay_margin_met =
      !Simulate(PlantModel(scenario.parameters.values), controller, *scenario.reference,
                WindField(scenario.wind, scenario.simulation.control_period_s), scenario.initial_state, delayed)
           .diverged;
  if (!gain_margin_met) cost += 100.0;
  if (!delay_margin_met) cost += 100.0;
  return std::isfinite(cost) ? cost : 1e6;
}

PidTuningResult TunePid(const Scenario& scenario, const PidGains& start, const PidTuningOptions& options) {
  const std::vector<std::vector<double PidGains::*>> groups = TunedGroups();
  const double bound = std::log(options.gain_range);
  auto gains_at = [&](const Eigen::VectorXd& log_scale) {
    PidGains g = start;
    for (size_t i = 0; i < groups.size(); ++i) {
      // Smoothly bounded (a clamp would leave flat plateaus that stall the simplex).
      const double s = bound * std::tanh(log_scale(i) / bound);
      for (double PidGains::*member : groups[i]) g.*member = start.*member * std::exp(s);
    }
    return g;
  };
  NelderMeadOptions nm;
  nm.max_evaluations = options.max_evaluations;
  const NelderMeadResult best =
      MinimiseNelderMead([&](const Eigen::VectorXd& v) { return PidTuningCost(scenario, gains_at(v), options); },
                         Eigen::VectorXd::Zero(groups.size()), nm);

  PidTuningResult result;
  result.start = start;
  result.start_cost = PidTuningCost(scenario, start, options);
  result.tuned = gains_at(best.minimum);
  result.tuned_cost = PidTuningCost(scenario, result.tuned, options, &result.tuned_run, &result.tuned_input_rate_rms);
  result.evaluations = best.evaluations;
  return result;
}

std::string PidGainsYaml(const PidGains& gains, const std::vector<std::string>& comment) {
  std::ostringstream out;
  for (const std::string& line : comment) out << "# " << line << "\n";
  for (const PidGainField& f : PidGainFields()) {
    out << f.key << ": " << FormatDouble(gains.*f.member) << "    # " << f.description << "\n";
  }
  return out.str();
}

}  // namespace heli
