// The closed-loop simulator: integration accuracy against a much finer integration,
// fourth-order convergence, zero-order hold and saturation, input delay, the airdrop
// event, and divergence detection with time and cause.
#include "runtime/simulation/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "runtime/control/pid_controller.h"
#include "runtime/scenario/scenario.h"
#include "tests/support/memory_recorder.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

using testing::MemoryRecorder;
using testing::SourcePath;

SimulationResult RunScenario(const Scenario& s, const Controller& c, FlightRecorder* recorder = nullptr,
                             const SimulationOptions* options = nullptr) {
  return Simulate(PlantModel(s.parameters.values), c, *s.reference, WindField(s.wind, s.simulation.control_period_s),
                  s.initial_state, options ? *options : s.simulation, recorder);
}

// Max difference of the plant states between two logs of the same schedule.
double MaxStateDifference(const MemoryRecorder& a, const MemoryRecorder& b, int first, int count) {
  double worst = 0.0;
  EXPECT_EQ(a.rows.size(), b.rows.size());
  for (size_t k = 0; k < std::min(a.rows.size(), b.rows.size()); ++k) {
    for (int i = first; i < first + count; ++i) worst = std::max(worst, std::abs(a.rows[k][i] - b.rows[k][i]));
  }
  return worst;
}

TEST(SimulatorTest, RecordingALogDoesNotChangeTheRun) {
  // The log's extra evaluations (true state derivative, rotor) must not touch the state of
  // the run (the inflow warm start), and the derivative it takes serves the period's first
  // RK4 stage as that stage's own would: with and without a recorder, the same bits, in the
  // ideal loop and in the realistic one (servos, delay, the EKF, the flight computer's
  // controller).
  const struct {
    const char* scenario;
    const char* duration;
  } runs[] = {{"scenarios/simulation_1.yaml", "duration_s=30"},
              {"scenarios/simulation_1_realistic.yaml", "duration_s=6"}};
  for (const auto& run : runs) {
    for (const char* name : {"pid", "backstepping"}) {
      const Scenario s = LoadScenario(SourcePath(run.scenario), {run.duration});
      const std::unique_ptr<Controller> controller = MakeScenarioController(s, name);
      MemoryRecorder log(*controller);
      const SimulationResult with = RunScenario(s, *controller, &log);
      const SimulationResult without = RunScenario(s, *controller);
      EXPECT_EQ(with.final_state, without.final_state) << run.scenario << " " << name;
      EXPECT_EQ(with.metrics.rms_position_error_m, without.metrics.rms_position_error_m) << run.scenario << " " << name;
      EXPECT_EQ(with.metrics.rms_yaw_error_rad, without.metrics.rms_yaw_error_rad) << run.scenario << " " << name;
      // window from 5 s
      EXPECT_EQ(log.rows.size(), static_cast<size_t>(with.metrics.samples + 500)) << run.scenario << " " << name;
    }
  }
}

TEST(SimulatorTest, MetricsBySaturatedInputAndInputRate) {
  // Saturation is counted per input over every sample; input rates are the RMS of the
  // applied inputs' first differences over the metrics window, as recomputed from the log.
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_2.yaml"));
  const std::unique_ptr<Controller> pid = MakeScenarioController(s, "pid");
  MemoryRecorder log(*pid);
  const SimulationResult r = RunScenario(s, *pid, &log);
  ASSERT_FALSE(r.diverged);
  const std::vector<double> t = log.Column("time");
  double any = 0.0;
  for (int i = 0; i < kNumInputs; ++i) {
    const std::vector<double> u = log.Column(plant::input::kInfo[i].name);
    double saturated = 0.0, sum = 0.0;
    int count = 0;
    for (size_t k = 0; k < u.size(); ++k) {
      saturated += std::abs(u[k]) >= s.simulation.input_limit ? 1.0 : 0.0;
      if (k > 0 && t[k] >= s.simulation.metrics_start_s - 1e-9) {
        const double rate = (u[k] - u[k - 1]) / s.simulation.control_period_s;
        sum += rate * rate;
        ++count;
      }
    }
    EXPECT_DOUBLE_EQ(r.saturated_fraction_by_input[i], saturated / u.size()) << i;
    EXPECT_NEAR(r.metrics.rms_input_rate_per_s[i], std::sqrt(sum / count), 1e-12) << i;
    any = std::max(any, r.saturated_fraction_by_input[i]);
  }
  // The gust saturates the lateral cyclic for a while: the summary must show it.
  EXPECT_GT(r.saturated_fraction_by_input[plant::input::kDeltaLat], 0.005);
  EXPECT_GE(r.saturated_fraction, any);
}

TEST(SimulatorTest, Rk4MatchesAMuchFinerIntegrationOfSimulationOne) {
  // Same control schedule (100 Hz, zero-order hold), plant integrated with 2 RK4 steps
  // per period (the default) and with 128: the difference is integration error only.
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"));
  const std::unique_ptr<Controller> pid = MakeScenarioController(s, "pid");
  std::vector<MemoryRecorder> logs(4, MemoryRecorder(*pid));
  const int substeps[] = {1, 2, 4, 128};
  for (int i = 0; i < 4; ++i) {
    SimulationOptions options = s.simulation;
    options.plant_substeps = substeps[i];
    ASSERT_FALSE(RunScenario(s, *pid, &logs[i], &options).diverged);
  }
  const int north = logs[0].Index("north");
  const double position_error = MaxStateDifference(logs[1], logs[3], north, 3);
  const double attitude_error = MaxStateDifference(logs[1], logs[3], logs[0].Index("roll"), 3);
  // Stated bound: 1e-6 m and 1e-6 rad over the 50 s flight (measured 2.6e-9 m, 3.0e-9 rad).
  EXPECT_LT(position_error, 1e-6);
  EXPECT_LT(attitude_error, 1e-6);
  // Fourth order: halving the step divides the error by about 16.
  const double e1 = MaxStateDifference(logs[0], logs[3], north, 17);
  const double e2 = MaxStateDifference(logs[1], logs[3], north, 17);
  const double e4 = MaxStateDifference(logs[2], logs[3], north, 17);
  EXPECT_NEAR(e1 / e2, 16.0, 3.0);
  EXPECT_NEAR(e2 / e4, 16.0, 3.0);
}

TEST(SimulatorTest, AirdropChangesThePlantMassAtItsTime) {
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"));
  const std::unique_ptr<Controller> pid = MakeScenarioController(s, "pid");
  MemoryRecorder log(*pid);
  ASSERT_FALSE(RunScenario(s, *pid, &log).diverged);
  const int mass = log.Index("mass");
  ASSERT_EQ(log.rows.size(), 5001u);  // one row per control step, 0..50 s
  EXPECT_DOUBLE_EQ(log.rows[2499][mass], 7.495);
  EXPECT_DOUBLE_EQ(log.rows[2500][mass], 6.0);  // t = 25 s
  EXPECT_DOUBLE_EQ(log.rows[2500][0], 25.0);
  // Lighter helicopter, same collective: it climbs right after the drop.
  const int down = log.Index("down");
  EXPECT_LT(log.rows[2550][down], log.rows[2500][down]);
}

// A controller that commands a fixed input (to check hold, saturation and delay).
class ConstantController : public Controller {
 public:
  explicit ConstantController(InputVector u, double switch_time = 1e9, InputVector after = InputVector::Zero())
      : u_(u), switch_time_(switch_time), after_(after) {}
  std::string name() const override { return "constant"; }
  InputVector Output(double t, const StateVector&, const InternalVector&, const ReferenceSample&) const override {
    return t < switch_time_ ? u_ : after_;
  }

 private:
  InputVector u_;
  double switch_time_;
  InputVector after_;
};

TEST(SimulatorTest, SubPeriodDelaysAreExact) {
  // A delay of 12.5 ms with 5 ms RK4 steps switches inside a step: the step is split
  // there.  The same flight with 1.25 ms steps (the switch on a step boundary) agrees to
  // integration accuracy; rounding the delay to the step (10 or 15 ms) would not.
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"duration_s=20"});
  const std::unique_ptr<Controller> pid = MakeScenarioController(s, "pid");
  auto final_position = [&](double delay, int substeps) {
    SimulationOptions options = s.simulation;
    options.input_delay_s = delay;
    options.plant_substeps = substeps;
    const SimulationResult r = RunScenario(s, *pid, nullptr, &options);
    EXPECT_FALSE(r.diverged);
    return Eigen::Vector3d(r.final_state.segment<3>(plant::state::kNorth));
  };
  const Eigen::Vector3d split = final_position(0.0125, 2), fine = final_position(0.0125, 8);
  const double integration = (split - fine).norm();
  const double rounded = std::min((split - final_position(0.010, 2)).norm(), (split - final_position(0.015, 2)).norm());
  EXPECT_LT(integration, 1e-7);
  EXPECT_GT(rounded, 100 * integration);
  // A whole-period delay is the same through simulation.input_delay_s and the actuators.
  SimulationOptions common = s.simulation, per_channel = s.simulation;
  common.input_delay_s = 0.02;
  for (auto& channel : per_channel.actuators.channels) channel.delay_s = 0.02;
  EXPECT_EQ(RunScenario(s, *pid, nullptr, &common).final_state,
            RunScenario(s, *pid, nullptr, &per_channel).final_state);
}

TEST(SimulatorTest, ServosLagAndRateLimitTheAppliedInputs) {
  // With the shipped digital servos the applied inputs (log columns delta_*) follow the
  // saturated commands with a lag and never move faster than the rate limit.
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"),
                                  {"duration_s=30", "actuators.preset=typical_digital_servo"});
  const std::unique_ptr<Controller> pid = MakeScenarioController(s, "pid");
  MemoryRecorder log(*pid);
  ASSERT_FALSE(RunScenario(s, *pid, &log).diverged);
  for (int i = 0; i < kNumInputs; ++i) {
    const std::string name = plant::input::kInfo[i].name;
    const std::vector<double> applied = log.Column(name), command = log.Column(name + "_cmd");
    const double limit = s.simulation.actuators.channels[i].rate_limit_per_s;
    double fastest = 0.0, largest_gap = 0.0;
    for (size_t k = 1; k < applied.size(); ++k) {
      fastest = std::max(fastest, std::abs(applied[k] - applied[k - 1]) / s.simulation.control_period_s);
      largest_gap = std::max(largest_gap, std::abs(applied[k] - std::clamp(command[k], -1.0, 1.0)));
    }
    EXPECT_LE(fastest, limit * (1 + 1e-9)) << name;
    EXPECT_GT(largest_gap, 0.0) << name;  // a servo, not a pass-through
  }
}

TEST(SimulatorTest, InputsAreSaturatedHeldAndDelayed) {
  Scenario s = LoadScenario(SourcePath("scenarios/hover.yaml"));
  s.simulation.duration_s = 1.0;
  InputVector high, low;
  high << 2.0, -3.0, 0.5, 0.0;
  low << 0.1, 0.1, 0.41, 0.0;
  const ConstantController controller(high, 0.5, low);
  MemoryRecorder log(controller);
  SimulationOptions options = s.simulation;
  options.envelope.max_position_error_m = 1e6;
  options.input_delay_s = 0.03;
  RunScenario(s, controller, &log, &options);
  const int lat = log.Index("delta_lat"), lat_cmd = log.Index("delta_lat_cmd");
  const int lon = log.Index("delta_lon");
  // Commanded 2 and -3 are applied as 1 and -1; the switch at 0.5 s acts 3 samples later.
  EXPECT_EQ(log.rows[10][lat_cmd], 2.0);
  EXPECT_EQ(log.rows[10][lat], 1.0);
  EXPECT_EQ(log.rows[10][lon], -1.0);
  EXPECT_EQ(log.rows[52][lat], 1.0);
  EXPECT_EQ(log.rows[53][lat], 0.1);
  EXPECT_EQ(log.rows[50][lat_cmd], 0.1);
}

TEST(SimulatorTest, DivergenceIsDetectedWithTimeAndCause) {
  Scenario s = LoadScenario(SourcePath("scenarios/hover.yaml"));
  // Full lateral cyclic: the helicopter rolls over; the run stops at the tilt limit.
  InputVector u;
  u << 1.0, 0.0, 0.4136, 0.0;
  const ConstantController roll_over(u);
  const SimulationResult r = RunScenario(s, roll_over);
  EXPECT_TRUE(r.diverged);
  EXPECT_GT(r.divergence_time_s, 0.0);
  EXPECT_LT(r.divergence_time_s, 5.0);
  EXPECT_NE(r.divergence_cause.find("roll"), std::string::npos) << r.divergence_cause;
  EXPECT_NE(r.divergence_cause.find("exceeds the envelope"), std::string::npos) << r.divergence_cause;
  EXPECT_NEAR(r.simulated_s + 0.01, r.divergence_time_s, 1e-9);

  // A destabilising PID (pitch feedback of the wrong sign) from a small pitch disturbance.
  PidGains bad = static_cast<const PidController&>(*MakeScenarioController(s, "pid")).gains();
  bad.k_pitch = -3.0;
  s.initial_state(plant::state::kPitch) = 0.01;
  const SimulationResult unstable = RunScenario(s, PidController(bad, 1.0));
  EXPECT_TRUE(unstable.diverged);
  EXPECT_FALSE(unstable.divergence_cause.empty());

  // A controller whose output is not finite.
  InputVector nan = InputVector::Constant(std::nan(""));
  const SimulationResult broken = RunScenario(s, ConstantController(nan));
  EXPECT_TRUE(broken.diverged);
  EXPECT_EQ(broken.divergence_time_s, 0.0);
  EXPECT_NE(broken.divergence_cause.find("not finite"), std::string::npos);
}

TEST(SimulatorTest, FrozenPidFliesBothPaperScenarios) {
  // Regression guard on the baseline: the frozen gains fly simulation 1 (with the
  // airdrop) and simulation 2 (with the 9 m/s gust) without diverging, at the accuracy
  // recorded in docs/pid-baseline.md.
  const Scenario s1 = LoadScenario(SourcePath("scenarios/simulation_1.yaml"));
  const SimulationResult r1 = RunScenario(s1, *MakeScenarioController(s1, "pid"));
  EXPECT_FALSE(r1.diverged);
  EXPECT_LT(r1.metrics.rms_position_error_m, 0.2);
  const Scenario s2 = LoadScenario(SourcePath("scenarios/simulation_2.yaml"));
  const SimulationResult r2 = RunScenario(s2, *MakeScenarioController(s2, "pid"));
  EXPECT_FALSE(r2.diverged);
  EXPECT_LT(r2.metrics.max_position_error_m, 2.0);
}

}  // namespace
}  // namespace heli
