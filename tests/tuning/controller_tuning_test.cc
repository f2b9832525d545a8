// The controller tuner (runtime/tuning/controller_tuning.h) and the loop-gain margin it flies:
// the search space maps the start to itself and stays inside the bounds; the cost is the
// documented sum, recomputed here from plain simulations; a short tuning lowers it, keeps
// groups tied and gives the same gains on one thread as on two; bad input is an InputError
// (exit 2 from `heli tune`) with a clear message.
#include "runtime/tuning/controller_tuning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/control/pid_controller.h"
#include "tests/support/cli_runner.h"
#include "tests/support/memory_recorder.h"
#include "tests/support/source_paths.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using testing::MemoryRecorder;
using testing::RunHeli;
using testing::SourcePath;

const std::vector<std::string> kShortSquare = {"events=[]", "duration_s=20",
                                               "controller.gains.pid.file=gains/pid_start.yaml"};

ControllerGains PidStartGains() {
  return ScenarioControllerGains(LoadScenario(SourcePath("scenarios/simulation_1.yaml"), kShortSquare), "pid");
}

TEST(GainSearchSpaceTest, StartsAtTheStartAndStaysInsideTheBounds) {
  const std::vector<TunableGain> gains = {{"kp_xy", {"kp_x_per_m", "kp_y_per_m"}, 0.01, 10.0},
                                          {"kd_z", {"kd_z_s_per_m"}, 0.1, 0.5},  // start 0.15: range clipped
                                          {"ki_z", {"ki_z_per_m_s"}, 0.0, 1.0, false}};
  const GainSearchSpace space(gains, PidStartGains(), 5.0);
  ASSERT_EQ(space.size(), 3);
  const std::vector<double> at_start = space.ValuesAt(Eigen::VectorXd::Zero(3));
  EXPECT_NEAR(at_start[0], 0.17, 1e-15);
  EXPECT_NEAR(at_start[1], 0.15, 1e-15);
  EXPECT_NEAR(at_start[2], 0.05, 1e-15);
  // Log scale: [start / 5, start x 5] intersected with the bounds; linear: the bounds.
  EXPECT_NEAR(space.lower(0), 0.17 / 5, 1e-15);
  EXPECT_NEAR(space.upper(0), 0.17 * 5, 1e-14);
  EXPECT_NEAR(space.lower(1), 0.15 / 5 > 0.1 ? 0.15 / 5 : 0.1, 1e-15);
  EXPECT_NEAR(space.upper(1), 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(space.lower(2), 0.0);
  EXPECT_DOUBLE_EQ(space.upper(2), 1.0);
  for (const double x : {-1e6, -3.0, 0.7, 40.0, 1e6}) {
    const std::vector<double> v = space.ValuesAt(Eigen::VectorXd::Constant(3, x));
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(v[i], space.lower(i)) << i << " at " << x;
      EXPECT_LE(v[i], space.upper(i)) << i << " at " << x;
    }
  }
  // Near the start a log coordinate is the logarithm of the gain.
  const std::vector<double> step = space.ValuesAt(Eigen::Vector3d(1e-4, 0.0, 0.0));
  EXPECT_NEAR(std::log(step[0] / 0.17), 1e-4, 1e-9);
  // A group's keys take the value.
  const ControllerGains applied = space.Apply(PidStartGains(), {0.3, 0.2, 0.5});
  EXPECT_EQ(applied.Number("kp_x_per_m"), 0.3);
  EXPECT_EQ(applied.Number("kp_y_per_m"), 0.3);
  EXPECT_EQ(applied.Number("ki_z_per_m_s"), 0.5);
  EXPECT_EQ(applied.Number("kd_yaw_s_per_rad"), 0.1);  // untouched
}

TEST(GainSearchSpaceTest, RejectsGroupsThatDifferStartsOutsideTheBoundsAndMissingKeys) {
  const ControllerGains start = PidStartGains();
  auto message = [&](const std::vector<TunableGain>& gains) {
    try {
      GainSearchSpace(gains, start, 5.0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"mixed", {"kp_x_per_m", "kd_x_s_per_m"}, 0.01, 10.0}}).find("one value"), std::string::npos);
  EXPECT_NE(message({{"kp", {"kp_x_per_m"}, 1.0, 10.0}}).find("outside the tunable range"), std::string::npos);
  EXPECT_NE(message({{"nope", {"no_such_gain"}, 1.0, 10.0}}).find("missing gain 'no_such_gain'"), std::string::npos);
}

// J recomputed from plain runs of the scenario: the documented sum, nothing hidden.
TEST(ControllerTuningTest, CostIsTheDocumentedSum) {
  TuningOptions options;
  options.jobs = 1;
  const TuningProblem problem("pid", FindController("pid").tunable_gains,
                              {{SourcePath("scenarios/simulation_1.yaml"), kShortSquare, true}}, {"loop_gain", "delay"},
                              MarginOptions{}, options);
  ASSERT_EQ(problem.simulations_per_candidate(), 3);
  const TuningEvaluation e = problem.Evaluate(problem.space().start_values());
  ASSERT_EQ(e.cases.size(), 3u);

  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), kShortSquare);
  const SimulationResult nominal = SimulateScenario(s, *MakeScenarioController(s, "pid"));
  ASSERT_FALSE(nominal.diverged);
  double rate = 0.0;
  for (const double r : nominal.metrics.rms_input_rate_per_s) rate += r * r / 4;
  double oscillation = 0.0;
  for (const OscillationFigures& f : nominal.metrics.oscillation) {
    oscillation += std::max(0.0, f.amplitude / 0.1 - 1.0) * std::max(0.0, 1.0 - f.damping_ratio / 0.1) *
                   (f.swings >= 4 && f.variance_share >= 0.5);
  }
  const double expected = nominal.metrics.rms_position_error_m + nominal.metrics.rms_yaw_error_rad +
                          0.1 * std::sqrt(rate) + 100.0 * std::max(0.0, nominal.saturated_fraction - 0.01) +
                          1.0 * oscillation;
  EXPECT_EQ(e.cases[0].margin, "");
  EXPECT_NEAR(e.cases[0].cost, expected, 1e-12);
  // The delay case is the scenario with 40 ms more delay.
  const Scenario delayed = LoadScenario(SourcePath("scenarios/simulation_1.yaml"),
                                        {"events=[]", "duration_s=20", "controller.gains.pid.file=gains/pid_start.yaml",
                                         "simulation.input_delay_s=0.04"});
  const SimulationResult late = SimulateScenario(delayed, *MakeScenarioController(delayed, "pid"));
  EXPECT_EQ(e.cases[2].margin, "delay");
  EXPECT_EQ(e.cases[2].run.metrics.rms_position_error_m, late.metrics.rms_position_error_m);
  const bool passes = !late.diverged && late.saturated_fraction <= 0.05;
  EXPECT_EQ(e.cases[2].passed, passes);
  EXPECT_EQ(e.cases[2].cost > 0.0, !passes);
  double sum = 0.0;
  for (const TuningCaseResult& c : e.cases) sum += c.cost;
  EXPECT_EQ(e.cost, sum);
}

// An oscillating input costs what it shows: the paper's backstepping gains behind the typical
// servos bang the longitudinal cyclic between its limits; the nominal run's cost holds 1 m x
// the oscillation excess (A / 0.1 - 1)(1 - damping / 0.1) per input and its verdict says so.
TEST(ControllerTuningTest, AnOscillationIsPricedInTheNominalCostAndNamedInTheVerdict) {
  const std::vector<std::string> overrides = {"events=[]", "duration_s=12", "actuators.preset=typical_digital_servo"};
  auto nominal_case = [&](double weight) {
    TuningOptions options;
    options.oscillation_weight_m = weight;
    const TuningProblem problem("backstepping", FindController("backstepping").tunable_gains,
                                {{SourcePath("scenarios/simulation_1.yaml"), overrides, false}}, {}, MarginOptions{},
                                options);
    return problem.Evaluate(problem.space().start_values()).cases.at(0);
  };
  const TuningCaseResult priced = nominal_case(1.0), free = nominal_case(0.0);
  const OscillationFigures& lon = priced.run.metrics.oscillation[plant::input::kDeltaLon];
  ASSERT_TRUE(lon.oscillating);
  const double excess = priced.run.metrics.oscillation_excess();
  EXPECT_GT(excess, 3.0);
  EXPECT_NEAR(priced.cost - free.cost, excess, 1e-12);
  EXPECT_NE(priced.verdict.find("oscillation on delta_lon (" + FormatNumber(lon.frequency_hz, 2) + " Hz"),
            std::string::npos)
      << priced.verdict;
  EXPECT_TRUE(priced.passed);  // a nominal run fails only by diverging
}

// A small problem: the PID on 20 s of the square from the reference's suggested gains, 40
// candidates, the loop-gain margin only.
TEST(ControllerTuningTest, ShortTuningLowersTheCostTiesGroupsAndIgnoresTheThreadCount) {
  auto tune = [](int jobs) {
    TuningOptions options;
    options.max_evaluations = 40;
    options.jobs = jobs;
    const TuningProblem problem("pid", FindController("pid").tunable_gains,
                                {{SourcePath("scenarios/simulation_1.yaml"), kShortSquare, true}}, {"loop_gain"},
                                MarginOptions{}, options);
    return Tune(problem, options);
  };
  const TuningResult one = tune(1);
  EXPECT_LT(one.tuned.cost, 0.7 * one.start.cost);
  EXPECT_EQ(one.evaluations, 40);
  for (const TuningCaseResult& c : one.tuned.cases) EXPECT_TRUE(c.passed) << c.margin << ": " << c.verdict;
  const TuningResult two = tune(2);
  ASSERT_EQ(one.tuned_values.size(), two.tuned_values.size());
  for (size_t i = 0; i < one.tuned_values.size(); ++i) EXPECT_EQ(one.tuned_values[i], two.tuned_values[i]) << i;
  EXPECT_EQ(one.tuned.cost, two.tuned.cost);

  // The gains file round-trips through the loader, layered on the start gains.
  TuningOptions options;
  const TuningProblem problem("pid", FindController("pid").tunable_gains,
                              {{SourcePath("scenarios/simulation_1.yaml"), kShortSquare, false}}, {}, MarginOptions{},
                              options);
  const std::string path = testing::WriteText("tuned.yaml", TunedGainsYaml(problem.space(), one.tuned_values, {"t"}));
  const Scenario reloaded =
      LoadScenario(SourcePath("scenarios/simulation_1.yaml"),
                   {"events=[]", "duration_s=20", "controller.gains.pid.file=[gains/pid_start.yaml, " + path + "]"});
  const PidGains g = static_cast<const PidController&>(*MakeScenarioController(reloaded, "pid")).gains();
  EXPECT_EQ(g.kp_x, one.tuned_values[3]);
  EXPECT_EQ(g.kp_y, one.tuned_values[3]);  // a group: one value
  EXPECT_EQ(g.kd_yaw, one.tuned_values[10]);
  EXPECT_EQ(g.collective_trim, 0.4136);  // not tuned
  EXPECT_EQ(SimulateScenario(reloaded, *MakeScenarioController(reloaded, "pid")).metrics.rms_position_error_m,
            one.tuned.cases[0].run.metrics.rms_position_error_m);
}

TEST(ControllerTuningTest, BadInputIsAnInputError) {
  const std::vector<TuningScenario> scenarios = {{SourcePath("scenarios/simulation_1.yaml"), kShortSquare, true}};
  auto message = [&](const std::vector<TunableGain>& tunable, const std::vector<std::string>& margins,
                     const TuningOptions& options) {
    try {
      TuningProblem("pid", tunable, scenarios, margins, MarginOptions{}, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::vector<TunableGain>& pid = FindController("pid").tunable_gains;
  EXPECT_NE(message({}, {}, {}).find("declares no tunable gains"), std::string::npos);
  EXPECT_NE(message(pid, {"no_such_margin"}, {}).find("unknown margin 'no_such_margin'"), std::string::npos);
  TuningOptions nan_weight;
  nan_weight.yaw_weight_m_per_rad = std::nan("");
  EXPECT_NE(message(pid, {}, nan_weight).find("yaw weight must be a finite number"), std::string::npos);
  TuningOptions no_range;
  no_range.gain_range = 1.0;
  EXPECT_NE(message(pid, {}, no_range).find("gain range must be a finite number > 1"), std::string::npos);
  TuningOptions negative_oscillation;
  negative_oscillation.oscillation_weight_m = -1.0;
  EXPECT_NE(message(pid, {}, negative_oscillation).find("oscillation weight must be a finite number >= 0"),
            std::string::npos);
  EXPECT_THROW(FindController("no_such_controller"), InputError);
}

TEST(ControllerTuningTest, CommandLineRejectsBadInputWithExitTwo) {
  const std::string scenario = SourcePath("scenarios/simulation_1.yaml") + " --set duration_s=6";
  const std::string out = testing::TempPath("never.yaml");
  std::string err;
  EXPECT_EQ(RunHeli("tune " + scenario + " --controller no_such --out " + out, &err), 2);
  EXPECT_NE(err.find("unknown controller 'no_such'"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("tune " + scenario + " --controller pid --input-rate-weight nan --out " + out, &err), 2);
  EXPECT_NE(err.find("input-rate weight must be a finite number"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("tune " + scenario + " --controller pid --gain-range 1 --out " + out, &err), 2);
  EXPECT_NE(err.find("gain range must be a finite number > 1"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("tune " + scenario + " --controller pid --gain-range 0.5 --out " + out, &err), 2);
  EXPECT_EQ(RunHeli("tune " + scenario + " --controller pid --margins-on nowhere --out " + out, &err), 2);
  EXPECT_NE(err.find("--margins-on nowhere: not among the tuning scenarios"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(out));
}

// simulation.loop_gain: the actuators receive u_trim + k (u - u_trim) of the saturated
// command, saturated again; k = 1 changes nothing, bit for bit.
TEST(LoopGainTest, ScalesTheCommandAboutTheTrimAtThePlantInput) {
  const std::string path = SourcePath("scenarios/simulation_1.yaml");
  const Scenario plain = LoadScenario(path, {"duration_s=12"});
  const Scenario unit = LoadScenario(path, {"duration_s=12", "simulation.loop_gain=1"});
  const Scenario doubled = LoadScenario(path, {"duration_s=12", "simulation.loop_gain=2"});
  const auto controller = MakeScenarioController(plain, "pid");
  MemoryRecorder a(*controller), b(*controller), c(*controller);
  SimulateScenario(plain, *controller, &a);
  SimulateScenario(unit, *controller, &b);
  SimulateScenario(doubled, *controller, &c);
  EXPECT_EQ(a.rows, b.rows);
  // The trim is the plant's hover trim at the start (the initial state is that trim).
  const InputVector trim = doubled.simulation.loop_gain_trim_input;
  EXPECT_NEAR(trim(plant::input::kDeltaCol), 0.4136, 1e-3);
  int differing = 0;
  for (int i = 0; i < kNumInputs; ++i) {
    const std::string name = plant::input::kInfo[i].name;
    const std::vector<double> applied = c.Column(name), command = c.Column(name + "_cmd");
    for (size_t k = 0; k < applied.size(); ++k) {
      const double u = std::clamp(command[k], -1.0, 1.0);
      EXPECT_EQ(applied[k], std::clamp(trim(i) + 2.0 * (u - trim(i)), -1.0, 1.0)) << name << " at " << k;
      differing += applied[k] != u;
    }
  }
  EXPECT_GT(differing, 1000);  // the square moves every input off its trim
}

TEST(LoopGainTest, OutOfRangeLoopGainIsAnError) {
  for (const char* bad : {"simulation.loop_gain=0", "simulation.loop_gain=11", "simulation.loop_gain=nan"}) {
    EXPECT_THROW(LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {bad}), InputError) << bad;
  }
}

}  // namespace
}  // namespace heli
