// Disturbance compensation of the backstepping controller (BacksteppingSettings::
// disturbance_compensation, docs/backstepping.md): the design model's thrust is the inverse
// of the collective inversion; the velocity observer recovers a known disturbance, its
// horizontal acceleration and its specific-force error along the thrust axis, at the rate
// its bandwidth says, when the velocity is made to obey the design model plus that
// disturbance; in closed loop a steady wind leaves no position offset with the feedforward
// and one without; and off (the default) the laws are the paper's.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "runtime/common/errors.h"
#include "runtime/control/backstepping_controller.h"
#include "runtime/scenario/scenario.h"
#include "tests/support/memory_recorder.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

using testing::MemoryRecorder;
using testing::SourcePath;

const char kRobustGains[] =
    "controller.gains.backstepping.file=[gains/backstepping.yaml, gains/backstepping_robust.yaml, "
    "gains/backstepping_force_balance.yaml]";
const std::string kGains = "controller.gains.backstepping.";

std::unique_ptr<Controller> MakeBackstepping(const Scenario& s) { return MakeScenarioController(s, "backstepping"); }

const BacksteppingController::Laws& LawsOf(const Controller& c) {
  return dynamic_cast<const BacksteppingController&>(c).laws();
}

TEST(DisturbanceCompensationTest, ThrustForCollectiveInvertsTheCollectiveInversion) {
  const Scenario s = LoadScenario(SourcePath("scenarios/hover.yaml"));
  const std::unique_ptr<Controller> controller = MakeBackstepping(s);
  const BacksteppingController::Laws& laws = LawsOf(*controller);
  for (const double thrust : {20.0, 73.5, 120.0}) {
    for (const Eigen::Vector3d& body_velocity :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, -2, 1), Eigen::Vector3d(-8, 3, -4)}) {
      const double collective = laws.CollectiveForThrust(thrust, body_velocity);
      EXPECT_NEAR(laws.ThrustForCollective(collective, body_velocity), thrust, 1e-6 * thrust)
          << thrust << " N at " << body_velocity.transpose();
    }
  }
}

// The velocity integrated as v_dot = (design model at the held input) + D d0, with the
// attitude held tilted: the observer's estimate settles on d0 (critically damped at w:
// error (1 + w t) e^-w t of the step), and half-way at about 1.68 / w.
TEST(DisturbanceCompensationTest, ObserverRecoversAKnownDisturbanceAtItsBandwidth) {
  const double w = 2.0;
  // The paper's gains (the Lyapunov mass law: no full-model evaluation) with the observer.
  const Scenario s = LoadScenario(
      SourcePath("scenarios/hover.yaml"),
      {kGains + "disturbance_compensation=true", kGains + "disturbance_observer_bandwidth_rad_s=" + std::to_string(w)});
  const std::unique_ptr<Controller> controller = MakeBackstepping(s);
  const BacksteppingController::Laws& laws = LawsOf(*controller);
  ASSERT_TRUE(laws.disturbance_observer());
  namespace st = plant::state;
  StateVector x = s.initial_state;
  x(st::kRoll) = 0.15;
  x(st::kPitch) = -0.1;
  x(st::kYaw) = 0.4;
  const ReferenceSample r = s.reference->Evaluate(0.0);
  InternalVector z;
  ASSERT_EQ(laws.InitialInternalState(x, r, &z), flight::Status::kOk);
  InputVector u;
  ASSERT_EQ(laws.Output(x, z, r, &u), flight::Status::kOk);
  u = u.cwiseMax(-1.0).cwiseMin(1.0);
  const Eigen::Vector3d d0(0.8, -0.5, 1.5);  // north, east [m/s^2]; along the thrust axis [m/s^2]
  const Eigen::Vector3d axis = BacksteppingController::Laws::ThrustAxis(x);
  const Eigen::Vector3d disturbance(d0(0) - d0(2) * axis(0), d0(1) - d0(2) * axis(1), -d0(2) * axis(2));
  const int d_hat = laws.layout().observed_disturbance();
  const double dt = 1e-3;
  double half_time = -1.0;
  for (int k = 0; k < 10000; ++k) {
    // Euler on (v, z): the velocity obeys the design model plus the disturbance; the
    // attitude and the position are held, so only the observer's own dynamics act.
    InternalVector z_dot;
    ASSERT_EQ(laws.InternalDerivative(x, z, r, u, &z_dot), flight::Status::kOk);
    const Eigen::Vector3d v_dot = laws.DesignModelAcceleration(x, z, u, axis) + disturbance;
    x.segment<3>(st::kVNorth) += dt * v_dot;
    z += dt * z_dot;
    if (half_time < 0.0 && z(d_hat) >= 0.5 * d0(0)) half_time = (k + 1) * dt;
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(z(d_hat + i), d0(i), 1e-3 * d0.norm()) << "component " << i;
  // (1 + w t) e^-w t = 1/2 at w t = 1.678.
  EXPECT_NEAR(half_time, 1.678 / w, 0.1 / w);
}

double MeanNorthOffset(const Scenario& s, double from_s) {
  const std::unique_ptr<Controller> controller = MakeBackstepping(s);
  MemoryRecorder log(*controller);
  const SimulationResult r = SimulateScenario(s, *controller, &log);
  EXPECT_FALSE(r.diverged) << r.divergence_cause;
  const std::vector<double> t = log.Column("time"), north = log.Column("north"), east = log.Column("east");
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < from_s) continue;
    sum += std::hypot(north[k], east[k]);
    ++n;
  }
  return sum / n;
}

// A steady 6.3 m/s wind at hover: the robust gains without the feedforward hold the
// helicopter off its point (no integral action in the velocity law); with it the offset
// goes (the observer's estimate is the integral action).
TEST(DisturbanceCompensationTest, ASteadyWindLeavesNoOffsetWithTheFeedforward) {
  const std::vector<std::string> windy = {kRobustGains, "wind.steady_ned_mps=[6, 2, 0]", "duration_s=30",
                                          kGains + "disturbance_compensation=false"};
  std::vector<std::string> compensated = windy;
  compensated.back() = kGains + "disturbance_compensation=true";
  const double without = MeanNorthOffset(LoadScenario(SourcePath("scenarios/hover.yaml"), windy), 20.0);
  const double with = MeanNorthOffset(LoadScenario(SourcePath("scenarios/hover.yaml"), compensated), 20.0);
  EXPECT_GT(without, 0.1);
  EXPECT_LT(with, 0.1 * without) << "without " << without << " m, with " << with << " m";
}

// Off by default: no observer states, and the reference the laws see is the reference.
TEST(DisturbanceCompensationTest, OffByDefaultTheLawIsThePapers) {
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_2.yaml"));
  const std::unique_ptr<Controller> controller = MakeBackstepping(s);
  const BacksteppingController::Laws& laws = LawsOf(*controller);
  EXPECT_FALSE(laws.settings().disturbance_compensation);
  EXPECT_FALSE(laws.disturbance_observer());
  const ReferenceSample r = s.reference->Evaluate(12.0);
  InternalVector z;
  ASSERT_EQ(laws.InitialInternalState(s.initial_state, r, &z), flight::Status::kOk);
  const ReferenceSample seen = laws.LawReference(s.initial_state, z, r);
  EXPECT_EQ(seen.acceleration, r.acceleration);
  EXPECT_EQ(seen.jerk, r.jerk);
}

TEST(DisturbanceCompensationTest, ANonPositiveBandwidthIsRejectedWhenTheObserverRuns) {
  EXPECT_THROW(MakeBackstepping(LoadScenario(
                   SourcePath("scenarios/hover.yaml"),
                   {kGains + "disturbance_compensation=true", kGains + "disturbance_observer_bandwidth_rad_s=0"})),
               InputError);
}

}  // namespace
}  // namespace heli
