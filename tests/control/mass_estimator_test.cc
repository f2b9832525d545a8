// The force-balance mass estimator (runtime/control/mass_estimator.h): against synthetic force
// balances with a known mass and wind, and in closed loop against the paper's Lyapunov law,
// whose estimate absorbs an updraft.
#include "runtime/control/mass_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "flight/rk4.h"
#include "runtime/common/errors.h"
#include "runtime/scenario/scenario.h"
#include "tests/support/memory_recorder.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

using testing::MemoryRecorder;
using testing::SourcePath;

// A vertical force balance m v_down_dot = m g - F(w, t) with a model force F(w) = F0(t) + S w:
// the estimator sees v_down and the model's F and dF/dw at its wind estimate.
struct Synthetic {
  double mass = 6.0, wind = 1.5, sensitivity = -20.0;  // truth [kg], [m/s], [N s/m]
  double excitation_mps2 = 0.0;                        // amplitude of a commanded climb acceleration
  double Force0(double t) const { return mass * (9.81 - excitation_mps2 * std::sin(2.0 * t)) - sensitivity * wind; }
};

// Integrates plant and estimator together; returns [mass estimate, wind estimate].
Eigen::Vector2d Estimate(const Synthetic& truth, double initial_mass, double duration_s, bool* adapted = nullptr) {
  ForceBalanceOptions options;
  const ForceBalanceEstimator estimator(options);
  using Y = Eigen::Matrix<double, ForceBalanceEstimator::kNumStates + 2, 1>;  // + v_down, m_hat
  Y y = Y::Zero();
  y.head<ForceBalanceEstimator::kNumStates>() = estimator.InitialState(0.0, truth.Force0(0.0), truth.sensitivity);
  y(ForceBalanceEstimator::kNumStates + 1) = initial_mass;
  bool any = false;
  auto derivative = [&](double t, const Y& state) {
    const ForceBalanceEstimator::State s = state.head<ForceBalanceEstimator::kNumStates>();
    const double w_hat = s(ForceBalanceEstimator::kWindEstimate);
    const double model_force = truth.Force0(t) + truth.sensitivity * w_hat;
    const double true_force = truth.Force0(t) + truth.sensitivity * truth.wind;
    const double v_down = state(ForceBalanceEstimator::kNumStates);
    ForceBalanceEstimator::State s_dot;
    const ForceBalanceEstimator::Rates rates = estimator.Derivative(
        s, v_down, model_force, truth.sensitivity, state(ForceBalanceEstimator::kNumStates + 1), &s_dot);
    any = any || rates.adapting;
    Y dy;
    dy << s_dot, 9.81 - true_force / truth.mass, rates.mass_kg_per_s;
    return dy;
  };
  for (double t = 0.0; t < duration_s - 1e-9; t += 0.005) y = Rk4Step(derivative, t, y, 0.005);
  if (adapted != nullptr) *adapted = any;
  return {y(ForceBalanceEstimator::kNumStates + 1), y(ForceBalanceEstimator::kWindEstimate)};
}

TEST(ForceBalanceEstimatorTest, WithVerticalExcitationTheMassAndTheWindAreBothFound) {
  Synthetic truth;
  truth.excitation_mps2 = 1.0;  // +-1 m/s^2 of commanded climb acceleration
  bool adapted = false;
  const Eigen::Vector2d estimate = Estimate(truth, 7.5, 20.0, &adapted);
  EXPECT_TRUE(adapted);
  EXPECT_NEAR(estimate(0), truth.mass, 0.01 * truth.mass);
  EXPECT_NEAR(estimate(1), truth.wind, 0.05);
}

TEST(ForceBalanceEstimatorTest, WithoutExcitationTheMassIsFrozenAndTheWindTakesTheForce) {
  Synthetic truth;  // hover: the force balance keeps one direction
  bool adapted = true;
  const Eigen::Vector2d estimate = Estimate(truth, 7.5, 20.0, &adapted);
  EXPECT_FALSE(adapted);
  EXPECT_EQ(estimate(0), 7.5);  // frozen, not drifting
  // The wind estimate balances the force with the mass it believes: S (w - w_hat) = (m_hat - m) g.
  EXPECT_NEAR(estimate(1), truth.wind + (7.5 - truth.mass) * 9.81 / truth.sensitivity, 0.01);
}

TEST(ForceBalanceEstimatorTest, OptionsOutsideTheirDomainAreRejected) {
  ForceBalanceOptions o;
  EXPECT_NO_THROW(CheckForceBalanceOptions(o));
  o.excitation_threshold = 0.0;
  EXPECT_THROW(CheckForceBalanceOptions(o), InputError);
  o = ForceBalanceOptions{};
  o.max_mass_std_kg = 0.5 * o.initial_mass_std_kg;
  EXPECT_THROW(CheckForceBalanceOptions(o), InputError);
  o = ForceBalanceOptions{};
  o.filter_time_constant_s = std::nan("");
  EXPECT_THROW(CheckForceBalanceOptions(o), InputError);
}

// Simulation 1 (the airdrop at 25 s, 7.495 -> 6.0 kg) in a steady vertical wind [m/s, down
// positive], flown by backstepping with the given mass estimator; the mass estimate at
// 20 s and at the end.
std::pair<double, double> MassInVerticalWind(double wind_down_mps, const std::string& estimator) {
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"),
                                  {"wind.steady_ned_mps=[0, 0, " + std::to_string(wind_down_mps) + "]",
                                   "controller.gains.backstepping.mass_estimator=" + estimator,
                                   "controller.gains.backstepping.initial_mass_estimate_kg=7.495"});
  const std::unique_ptr<Controller> controller = MakeScenarioController(s, "backstepping");
  MemoryRecorder log(*controller);
  const SimulationResult result = SimulateScenario(s, *controller, &log);
  EXPECT_FALSE(result.diverged) << result.divergence_cause;
  const std::vector<double> t = log.Column("time"), mass = log.Column("mass_estimate");
  size_t at_20 = 0;
  while (at_20 + 1 < t.size() && t[at_20] < 20.0) ++at_20;
  return {mass[at_20], mass.back()};
}

TEST(ForceBalanceEstimatorTest, InAnUpdraftOrADowndraftTheMassDoesNotDriftAndFollowsTheAirdrop) {
  for (const double wind : {-5.0, 5.0}) {
    // The paper's law absorbs the wind into the mass (a test that would fail without the
    // force-balance estimator) ...
    const double lyapunov_20 = MassInVerticalWind(wind, "lyapunov").first;
    EXPECT_GT(std::abs(lyapunov_20 - 7.495), 0.3 * 7.495) << wind;
    // ... the force-balance estimator keeps it (within 3 %) and follows the airdrop (5 %).
    const auto [before, after] = MassInVerticalWind(wind, "force_balance");
    EXPECT_NEAR(before, 7.495, 0.03 * 7.495) << wind;
    EXPECT_NEAR(after, 6.0, 0.05 * 6.0) << wind;
  }
}

TEST(ForceBalanceEstimatorTest, InPureHoverTheMassIsFrozen) {
  auto hover_mass = [](const std::string& estimator, std::vector<double>* adapting) {
    const Scenario s = LoadScenario(SourcePath("scenarios/hover.yaml"),
                                    {"controller.gains.backstepping.mass_estimator=" + estimator,
                                     "controller.gains.backstepping.initial_mass_estimate_kg=7.495"});
    const std::unique_ptr<Controller> controller = MakeScenarioController(s, "backstepping");
    MemoryRecorder log(*controller);
    EXPECT_FALSE(SimulateScenario(s, *controller, &log).diverged);
    *adapting = log.Column("mass_adapting");
    return log.Column("mass_estimate");
  };
  std::vector<double> adapting;
  // The paper's law moves the estimate in hover (it absorbs the design model's thrust error) ...
  const std::vector<double> lyapunov = hover_mass("lyapunov", &adapting);
  EXPECT_GT(std::abs(lyapunov.back() - 7.495), 0.05);
  // ... the force-balance estimator has nothing to tell a mass from a wind there: frozen.
  for (const double m : hover_mass("force_balance", &adapting)) ASSERT_EQ(m, 7.495);
  for (const double a : adapting) ASSERT_EQ(a, 0.0);
}

TEST(ForceBalanceEstimatorTest, AnUnknownEstimatorIsAnInputErrorListingTheChoices) {
  try {
    MakeScenarioController(LoadScenario(SourcePath("scenarios/simulation_1.yaml"),
                                        {"controller.gains.backstepping.mass_estimator=kalman"}),
                           "backstepping");
    ADD_FAILURE() << "unknown estimator accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("controller.gains.backstepping.mass_estimator"), std::string::npos) << what;
    EXPECT_NE(what.find("lyapunov, force_balance"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace heli
