// The frozen robust gains (scenarios/gains/*_robust.yaml, docs/tuning.md) keep the margins
// they were tuned under: on the paper's scenarios with 40 ms more input delay, with the
// typical servos, and with the loop gain at the plant input doubled, no divergence and no
// input saturated on more than 5 % of the samples; the realistic presets, which fly them,
// hold the same, and with 40 ms more delay the backstepping does not diverge.  The overrides are written here, not
// taken from the tuner, so that a change of the tuner's margin cases cannot silently weaken the test.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runtime/scenario/scenario.h"
#include "tests/support/sanitizer_build.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

using testing::SourcePath;

// The tuner's margin limit on the saturated fraction (of any input, and so of each).
constexpr double kMaxSaturatedFraction = 0.05;

struct RobustCase {
  const char* name;
  const char* controller;
  const char* gains;  // the override layering the robust file on the paper's gains
  const char* scenario;
  std::vector<std::string> margin;  // the overrides that make the margin case
};

std::ostream& operator<<(std::ostream& out, const RobustCase& c) { return out << c.name; }

const char kPidRobust[] = "controller.gains.pid.file=[gains/pid.yaml, gains/pid_robust.yaml]";

class RobustGainsTest : public ::testing::TestWithParam<RobustCase> {};

TEST_P(RobustGainsTest, KeepsItsMargin) {
  const RobustCase& c = GetParam();
  std::vector<std::string> overrides = {c.gains};
  overrides.insert(overrides.end(), c.margin.begin(), c.margin.end());
  const Scenario s = LoadScenario(SourcePath(c.scenario), overrides);
  const SimulationResult r = SimulateScenario(s, *MakeScenarioController(s, c.controller));
  ASSERT_FALSE(r.diverged) << "diverged at " << r.divergence_time_s << " s: " << r.divergence_cause;
  EXPECT_LE(r.saturated_fraction, kMaxSaturatedFraction);
  for (int i = 0; i < kNumInputs; ++i) {
    EXPECT_LE(r.saturated_fraction_by_input[i], kMaxSaturatedFraction) << plant::input::kInfo[i].name;
  }
  // It still tracks (a loose bound: the margin cases fly, they need not fly well).
  EXPECT_LT(r.metrics.max_position_error_m, 3.0);
}

INSTANTIATE_TEST_SUITE_P(
    Pid, RobustGainsTest,
    ::testing::Values(
        RobustCase{
            "sim1_delay_40ms", "pid", kPidRobust, "scenarios/simulation_1.yaml", {"simulation.input_delay_s=0.04"}},
        RobustCase{"sim1_servos",
                   "pid",
                   kPidRobust,
                   "scenarios/simulation_1.yaml",
                   {"actuators.preset=typical_digital_servo"}},
        RobustCase{"sim1_loop_gain_x2", "pid", kPidRobust, "scenarios/simulation_1.yaml", {"simulation.loop_gain=2"}},
        RobustCase{
            "sim2_delay_40ms", "pid", kPidRobust, "scenarios/simulation_2.yaml", {"simulation.input_delay_s=0.04"}},
        RobustCase{"sim2_servos",
                   "pid",
                   kPidRobust,
                   "scenarios/simulation_2.yaml",
                   {"actuators.preset=typical_digital_servo"}},
        RobustCase{"sim2_loop_gain_x2", "pid", kPidRobust, "scenarios/simulation_2.yaml", {"simulation.loop_gain=2"}},
        // The disturbance-rejection case of the tuning set (issue 23): turbulence and an updraft.
        RobustCase{"turbulence_delay_40ms",
                   "pid",
                   kPidRobust,
                   "scenarios/hover_turbulence_updraft.yaml",
                   {"simulation.input_delay_s=0.04"}},
        RobustCase{"turbulence_servos",
                   "pid",
                   kPidRobust,
                   "scenarios/hover_turbulence_updraft.yaml",
                   {"actuators.preset=typical_digital_servo"}},
        // The realistic presets fly the robust gains as shipped.
        RobustCase{"sim1_realistic", "pid", "duration_s=50", "scenarios/simulation_1_realistic.yaml", {}},
        RobustCase{"sim2_realistic", "pid", "duration_s=60", "scenarios/simulation_2_realistic.yaml", {}}),
    [](const ::testing::TestParamInfo<RobustCase>& info) { return std::string(info.param.name); });

const char kBacksteppingRobust[] =
    "controller.gains.backstepping.file=[gains/backstepping.yaml, gains/backstepping_robust.yaml, "
    "gains/backstepping_force_balance.yaml]";

// The robust backstepping gains with the force-balance mass estimator, with the filter and
// the model derivative sources.
INSTANTIATE_TEST_SUITE_P(
    Backstepping, RobustGainsTest,
    ::testing::Values(
        RobustCase{"sim1_delay_40ms",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/simulation_1.yaml",
                   {"simulation.input_delay_s=0.04"}},
        RobustCase{"sim1_servos",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/simulation_1.yaml",
                   {"actuators.preset=typical_digital_servo"}},
        RobustCase{"sim1_loop_gain_x2",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/simulation_1.yaml",
                   {"simulation.loop_gain=2"}},
        RobustCase{"sim2_delay_40ms",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/simulation_2.yaml",
                   {"simulation.input_delay_s=0.04"}},
        RobustCase{"sim2_servos",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/simulation_2.yaml",
                   {"actuators.preset=typical_digital_servo"}},
        // The margin the previous tuning missed (a 10 Hz limit cycle, 10 % saturated).
        RobustCase{"sim2_loop_gain_x2",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/simulation_2.yaml",
                   {"simulation.loop_gain=2"}},
        // Turbulence with 40 ms more delay: the third version of the robust gains limit-cycled
        // here (25 % of the longitudinal cyclic saturated); the disturbance compensation and the
        // heave network's leakage hold it (scenarios/gains/backstepping_robust.yaml).
        RobustCase{"turbulence_delay_40ms",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/hover_turbulence_updraft.yaml",
                   {"simulation.input_delay_s=0.04"}},
        RobustCase{"turbulence_servos",
                   "backstepping",
                   kBacksteppingRobust,
                   "scenarios/hover_turbulence_updraft.yaml",
                   {"actuators.preset=typical_digital_servo"}},
        RobustCase{"sim1_realistic", "backstepping", "duration_s=50", "scenarios/simulation_1_realistic.yaml", {}},
        RobustCase{"sim2_realistic", "backstepping", "duration_s=60", "scenarios/simulation_2_realistic.yaml", {}},
        RobustCase{"sim1_realistic_model",
                   "backstepping",
                   "controller.derivatives=model",
                   "scenarios/simulation_1_realistic.yaml",
                   {}}),
    [](const ::testing::TestParamInfo<RobustCase>& info) { return std::string(info.param.name); });

// The realistic presets with 40 ms more delay (60 ms in all, on top of the servos): the
// robust backstepping does not diverge, with the filter and with the model source (its cyclic
// saturates often there: 15-50 % of the samples, so the margin test's 5 % is not asked).  In
// simulation 1 it stays within 3 m.  In simulation 2 (the 15.6 m/s body-axis gust step) the
// fourth version of the gains comes within 5.6 m (filter) and 3.2 m (model), the third within
// 2.1 and 2.8 m: the price of the turbulence margin it holds and the third did not
// (docs/tuning.md).  The bound asked there is 6 m.  The sanitizer build flies the filter
// alone: the model source's realistic flights are the slowest there, and its code is
// sanitized by BacksteppingControllerTest's flights.
TEST(RealisticLoopTest, FortyMillisecondsMoreDelayDoNotMakeTheRobustBacksteppingDiverge) {
  const std::vector<const char*> sources =
      testing::kSanitizerBuild ? std::vector<const char*>{"filter"} : std::vector<const char*>{"filter", "model"};
  for (const char* scenario : {"scenarios/simulation_1_realistic.yaml", "scenarios/simulation_2_realistic.yaml"}) {
    const double bound = std::string(scenario).find("simulation_1") != std::string::npos ? 3.0 : 6.0;
    for (const char* derivatives : sources) {
      const Scenario s = LoadScenario(SourcePath(scenario), {std::string("controller.derivatives=") + derivatives,
                                                             "simulation.input_delay_s=0.06"});
      const SimulationResult r = SimulateScenario(s, *MakeScenarioController(s, "backstepping"));
      EXPECT_FALSE(r.diverged) << scenario << " " << derivatives << ": " << r.divergence_cause;
      EXPECT_LT(r.metrics.max_position_error_m, bound) << scenario << " " << derivatives;
    }
  }
}

// The paper's gains do not hold these margins: the test above is not vacuous.
TEST(PaperGainsTest, ThePaperPidGainsFailTheDelayMargin) {
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"simulation.input_delay_s=0.04"});
  const SimulationResult r = SimulateScenario(s, *MakeScenarioController(s, "pid"));
  EXPECT_TRUE(r.diverged || r.saturated_fraction > kMaxSaturatedFraction);
}

TEST(PaperGainsTest, ThePaperBacksteppingGainsFailTheDelayMargin) {
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"simulation.input_delay_s=0.04"});
  const SimulationResult r = SimulateScenario(s, *MakeScenarioController(s, "backstepping"));
  EXPECT_TRUE(r.diverged || r.saturated_fraction > kMaxSaturatedFraction);
}

}  // namespace
}  // namespace heli
