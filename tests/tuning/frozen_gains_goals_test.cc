// The frozen robust gains against the performance goals of issue 23 (docs/tuning.md, "The
// frozen gains and what they do"): the backstepping (scenarios/gains/backstepping_robust.yaml,
// with its disturbance compensation) against the robust PID (pid_robust.yaml) on the
// presets as shipped.  Each bound is the goal where the gains reach it and, where they do not
// (simulation 2 in the ideal loop: 0.56 x, goal 0.5 x), what they reach, so that a change that
// loses it fails; and no preset of the tuning set flags an oscillation, for either
// controller.  Labelled slow (16 flights: 2 s in the release build, minutes under the sanitizers).
#include <gtest/gtest.h>

#include <string>

#include "runtime/scenario/scenario.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

using testing::SourcePath;

const char kPidRobust[] = "controller.gains.pid.file=[gains/pid.yaml, gains/pid_robust.yaml]";
const char kBacksteppingRobust[] =
    "controller.gains.backstepping.file=[gains/backstepping.yaml, gains/backstepping_robust.yaml, "
    "gains/backstepping_force_balance.yaml]";

struct Pair {
  TrackingMetrics pid, backstepping;
};

Pair Fly(const std::string& scenario) {
  Pair p;
  for (const char* name : {"pid", "backstepping"}) {
    const std::string gains = std::string(name) == "pid" ? kPidRobust : kBacksteppingRobust;
    const Scenario s = LoadScenario(SourcePath("scenarios/" + scenario + ".yaml"), {gains});
    const SimulationResult r = SimulateScenario(s, *MakeScenarioController(s, name));
    EXPECT_FALSE(r.diverged) << scenario << " " << name << ": " << r.divergence_cause;
    EXPECT_FALSE(r.metrics.any_oscillation()) << scenario << " " << name << " oscillates";
    (std::string(name) == "pid" ? p.pid : p.backstepping) = r.metrics;
  }
  return p;
}

TEST(FrozenGainsGoalsTest, TheBacksteppingRejectsSimulationTwosGustBetterThanThePid) {
  const Pair p = Fly("simulation_2");
  EXPECT_LT(p.backstepping.rms_position_error_m, 0.6 * p.pid.rms_position_error_m);
}

TEST(FrozenGainsGoalsTest, WithAnRtkReceiverTheBacksteppingHalvesThePidsError) {
  for (const char* scenario : {"simulation_1_realistic_rtk", "simulation_2_realistic_rtk"}) {
    const Pair p = Fly(scenario);
    EXPECT_LE(p.backstepping.rms_position_error_m, 0.5 * p.pid.rms_position_error_m) << scenario;
  }
}

TEST(FrozenGainsGoalsTest, WithAStandaloneReceiverTheBacksteppingIsNoWorseThanThePid) {
  for (const char* scenario : {"simulation_1_realistic", "simulation_2_realistic"}) {
    const Pair p = Fly(scenario);
    EXPECT_LE(p.backstepping.rms_position_error_m, p.pid.rms_position_error_m) << scenario;
  }
}

TEST(FrozenGainsGoalsTest, NoPresetOfTheTuningSetOscillates) {
  // Fly checks the oscillation flags; these are the tuning set's other presets.
  for (const char* scenario : {"simulation_1", "figure_eight_3mps", "hover_turbulence_updraft"}) Fly(scenario);
}

}  // namespace
}  // namespace heli
