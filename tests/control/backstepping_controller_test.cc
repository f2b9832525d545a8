// The backstepping controller in closed loop: errors decay as the design says, the mass
// estimate converges, the paper's scenarios fly without divergence with every variant
// and better than the PID, the command filter's error falls with its bandwidth, the
// exact derivatives match finite differences along the flight, and the guards hold on
// crafted singular states.
#include "runtime/control/backstepping_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "flight/rk4.h"
#include "runtime/campaign/derivative_study.h"
#include "runtime/common/errors.h"
#include "runtime/model/plant_model.h"
#include "runtime/model/trim.h"
#include "runtime/scenario/scenario.h"
#include "tests/support/memory_recorder.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

using testing::MemoryRecorder;
using testing::SourcePath;

SimulationResult Fly(const Scenario& s, const Controller& c, FlightRecorder* recorder = nullptr) {
  return SimulateScenario(s, c, recorder);
}

TEST(BacksteppingControllerTest, WithTheTrueMassTrackingErrorsDecayAsDesigned) {
  // The plant holds only what the design models (no fuselage drag or fin), the mass is
  // known, the networks are off: the nominal backstepping loop.  Heave then obeys
  // z_e'' + 2 k_z z_e' + (k_z^2 + 1/m) z_e = 0 (the z_e cross term of T_int adds 1/m).
  const std::string g = "controller.gains.backstepping.";
  Scenario s = LoadScenario(SourcePath("scenarios/hover.yaml"),
                            {"controller.derivatives=analytic", g + "initial_mass_estimate_kg=7.495", g + "mass_gain=0",
                             g + "zeta_1=0", g + "zeta_2=0", g + "zeta_3=0", g + "zeta_4=0", "duration_s=12"});
  namespace pa = plant::parameter;
  for (const int i : {pa::kFuselageAreaX, pa::kFuselageAreaY, pa::kFuselageAreaZ, pa::kFinArea})
    s.parameters.values(i) = 0.0;
  TrimCondition hover;
  s.initial_state = SolveTrim(PlantModel(s.parameters.values), hover).state;
  const double z0 = 0.5, psi0 = 0.3;
  s.initial_state(plant::state::kNorth) = 1.0;
  s.initial_state(plant::state::kEast) = -1.0;
  s.initial_state(plant::state::kDown) = -10.0 + z0;
  s.initial_state(plant::state::kYaw) = psi0;
  const std::unique_ptr<Controller> controller = MakeScenarioController(s, "backstepping");
  MemoryRecorder log(*controller);
  ASSERT_FALSE(Fly(s, *controller, &log).diverged);
  const std::vector<double> t = log.Column("time"), z_e = log.Column("altitude_error"), psi_e = log.Column("yaw_error"),
                            north = log.Column("north"), east = log.Column("east");
  const double k_z = 1.5, m = 7.495, beta = std::sqrt(1.0 / m);
  for (size_t k = 0; k < t.size() && t[k] <= 6.0; ++k) {
    const double design = z0 * std::exp(-k_z * t[k]) * (std::cos(beta * t[k]) + k_z / beta * std::sin(beta * t[k]));
    EXPECT_NEAR(z_e[k], design, 0.05 * z0) << "t = " << t[k];
  }
  // Heading: psi_e' = g_psi r_e - k_psi psi_e with r_e fast (k_r = 8): about exp(-2 t).
  EXPECT_NEAR(psi_e[100] / psi0, std::exp(-2.0), 0.06);
  EXPECT_NEAR(psi_e[200] / psi0, std::exp(-4.0), 0.02);
  // Position: the slowest design pole is -K_P = -1 1/s.
  const double p0 = std::hypot(1.0, 1.0);
  EXPECT_LT(std::hypot(north[400], east[400]), 0.05 * p0);
  EXPECT_LT(std::hypot(north.back(), east.back()), 1e-3 * p0);
  EXPECT_LT(std::abs(z_e.back()), 1e-3);
}

TEST(BacksteppingControllerTest, MassEstimateConvergesInSimulationOne) {
  for (const char* source : {"filter", "analytic"}) {
    const Scenario s =
        LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {std::string("controller.derivatives=") + source});
    const std::unique_ptr<Controller> controller = MakeScenarioController(s, "backstepping");
    MemoryRecorder log(*controller);
    ASSERT_FALSE(Fly(s, *controller, &log).diverged);
    const std::vector<double> t = log.Column("time"), m = log.Column("mass_estimate");
    EXPECT_EQ(m.front(), 0.5);  // the paper's initial estimate
    // Within 5 % of the true mass from 5 s to the drop, and of 6.0 kg from 10 s after it.
    for (size_t k = 0; k < t.size(); ++k) {
      if (t[k] >= 5.0 && t[k] < 25.0) {
        EXPECT_NEAR(m[k], 7.495, 0.05 * 7.495) << source << " t " << t[k];
      }
      if (t[k] >= 35.0) {
        EXPECT_NEAR(m[k], 6.0, 0.05 * 6.0) << source << " t " << t[k];
      }
    }
  }
}

TEST(BacksteppingControllerTest, PaperScenariosFlyWithEveryVariantAndBeatThePid) {
  for (const char* scenario : {"scenarios/simulation_1.yaml", "scenarios/simulation_2.yaml"}) {
    const Scenario s = LoadScenario(SourcePath(scenario));
    const SimulationResult pid = Fly(s, *MakeScenarioController(s, "pid"));
    ASSERT_FALSE(pid.diverged);
    for (const auto& [name, source] : std::vector<std::pair<std::string, std::string>>{
             {"backstepping", "filter"}, {"backstepping", "analytic"}, {"backstepping_full_weights", "filter"}}) {
      const Scenario sv = LoadScenario(SourcePath(scenario), {"controller.derivatives=" + source});
      const SimulationResult r = Fly(sv, *MakeScenarioController(sv, name));
      EXPECT_FALSE(r.diverged) << scenario << " " << name << " " << source << ": " << r.divergence_cause;
      EXPECT_LT(r.metrics.rms_position_error_m, pid.metrics.rms_position_error_m)
          << scenario << " " << name << " " << source;
    }
  }
}

TEST(BacksteppingControllerTest, CommandFilterErrorFallsAsItsNaturalFrequencyRises) {
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"duration_s=30"});
  const DerivativeStudy study = StudyDerivatives(s, "backstepping", {0.5, 1.0, 2.0});
  ASSERT_EQ(study.frequency_sweep.size(), 3u);
  for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_GT(study.frequency_sweep[i].error(DerivativeSource::kFilter, d).relative,
                study.frequency_sweep[i + 1].error(DerivativeSource::kFilter, d).relative)
          << kVirtualControlDerivativeNames[d];
    }
  }
  // The heading virtual control is fast: there the analytic derivative is far better.
  const DerivativeRun& flown = study.run(DerivativeSource::kFilter);
  EXPECT_LT(flown.error(DerivativeSource::kAnalytic, 4).relative, 0.01);
  EXPECT_GT(flown.error(DerivativeSource::kFilter, 4).relative, 0.05);
}

TEST(BacksteppingControllerTest, ExactDerivativesMatchFiniteDifferencesAlongTheFlight) {
  for (const char* source : {"filter", "analytic", "model"}) {
    const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"),
                                    {std::string("controller.derivatives=") + source, "duration_s=30"});
    const std::unique_ptr<Controller> controller = MakeScenarioController(s, "backstepping");
    MemoryRecorder log(*controller);
    ASSERT_FALSE(Fly(s, *controller, &log).diverged);
    for (const char* name : kVirtualControlDerivativeNames) {
      // With the model source alpha_R holds the model's alpha_V_dot, a function of the held
      // input, which steps at every sample: its samples are not a smooth function of time.
      // (Along the model between samples it is held in ModelDerivativesMatchCentral...)
      if (std::string(source) == "model" && std::string(name).rfind("alpha_r_", 0) == 0) continue;
      const std::vector<double> value = log.Column(name), exact = log.Column(std::string(name) + "_dot_exact");
      double error2 = 0.0, exact2 = 0.0;
      for (size_t k = 1; k + 1 < value.size(); ++k) {
        // Leg starts (5, 15, 25 s): the minimum-jerk reference's jerk steps there, and
        // with the analytic source alpha_R (built on alpha_V_dot, which holds the jerk)
        // steps with it: its derivative is an impulse no pointwise value can match.
        if (std::abs(std::remainder(k * 0.01 - 5.0, 10.0)) < 0.015) continue;
        const double numeric = (value[k + 1] - value[k - 1]) / 0.02;
        error2 += (numeric - exact[k]) * (numeric - exact[k]);
        exact2 += exact[k] * exact[k];
      }
      // Central differences of 10 ms samples: a few per cent where the reference's jerk jumps.
      EXPECT_LT(std::sqrt(error2 / exact2), 0.05) << source << " " << name;
    }
  }
}

// The model source's derivatives are the virtual controls' rates of change along the
// full plant model: held against central differences of the virtual controls evaluated
// along a trajectory of that model (RK4, inputs held, the adaptive and filter states moved
// with their rates), at a state away from trim.
TEST(BacksteppingControllerTest, ModelDerivativesMatchCentralDifferencesAlongTheFullModel) {
  for (const char* source : {"filter", "model"}) {
    const Scenario s =
        LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {std::string("controller.derivatives=") + source});
    const auto made = MakeScenarioController(s, "backstepping");
    const auto& controller = static_cast<const BacksteppingController&>(*made);
    const double t0 = 11.0;  // mid-leg: the reference moves
    const ReferenceSample r0 = s.reference->Evaluate(t0);
    StateVector x0 = StateVector::Zero();
    x0.segment<3>(plant::state::kNorth) = r0.position + Eigen::Vector3d(0.4, -0.3, 0.2);
    x0.segment<3>(plant::state::kVNorth) = r0.velocity + Eigen::Vector3d(0.3, 0.2, -0.1);
    x0.segment<3>(plant::state::kRoll) << 0.04, -0.06, r0.yaw + 0.1;
    x0.segment<3>(plant::state::kRollRate) << 0.08, -0.05, 0.06;
    x0(plant::state::kFlapLon) = 0.01;
    x0(plant::state::kFlapLat) = -0.008;
    // Adaptive states inside their bounds (the projection clamps them there).
    InternalVector z0 = controller.InitialInternalState(x0, r0);
    z0(bs::adaptive::kMassEstimate) = 7.0;
    z0.segment<bs::kNumNetworks>(bs::adaptive::kGammaHat1).setConstant(0.5);
    z0(bs::adaptive::kHeaveBias) = 2.0;
    const InputVector u = controller.Output(t0, x0, z0, r0).cwiseMax(-1.0).cwiseMin(1.0);
    InternalVector z_dot;
    controller.InternalDerivative(t0, x0, z0, r0, u, &z_dot);
    // The model the controller differentiates along: its design set, its mass estimate.
    ParameterVector p = controller.settings().design_parameters;
    p(plant::parameter::kMass) = z0(0);
    const PlantModel model(p);
    // ... and its heave-disturbance estimate, a downward force.
    auto f = [&](const StateVector& y) {
      StateVector y_dot = model.Derivative(y, u, WindVector::Zero());
      y_dot(plant::state::kVDown) += z0(bs::adaptive::kHeaveBias) / z0(bs::adaptive::kMassEstimate);
      return y_dot;
    };
    ControllerSnapshot snapshot;
    snapshot.time_s = t0;
    snapshot.state = x0;
    snapshot.internal = z0;
    snapshot.reference = r0;
    snapshot.applied_input = u;
    snapshot.state_derivative = f(x0);
    const BacksteppingController::DerivativeReport report = controller.Derivatives(snapshot);

    const double h = 1e-5;
    auto virtual_controls = [&](double step) {
      const StateVector x = Rk4Step([&](double, const StateVector& y) { return f(y); }, t0, x0, step);
      const InternalVector z = z0 + step * z_dot;
      const BacksteppingController::Evaluation e = controller.Evaluate(x, z, s.reference->Evaluate(t0 + step), &u);
      BacksteppingController::DerivativeReport::Vector v;
      v << e.alpha_v, e.alpha_r, e.alpha_psi;
      return v;
    };
    const BacksteppingController::DerivativeReport::Vector numeric =
        (virtual_controls(h) - virtual_controls(-h)) / (2.0 * h);
    // The model source's own derivatives with `u` acting (at a sample it iterates on u).
    const bool model_source = std::string(source) == "model";
    const BacksteppingController::DerivativeReport::Vector along_model =
        model_source
            ? BacksteppingController::DerivativeReport::Vector(controller.Evaluate(x0, z0, r0, &u).model_derivatives)
            : report.model;
    for (int i = 0; i < numeric.size(); ++i) {
      const double tolerance = 1e-5;
      EXPECT_NEAR(along_model(i), numeric(i), tolerance * std::max(1.0, std::abs(numeric(i))))
          << source << " " << kVirtualControlDerivativeNames[i];
    }
    // Along the same model, the "exact" column (the true state derivative given) agrees.
    if (!model_source) {
      EXPECT_LT((report.exact - report.model).norm(), 1e-9 * std::max(1.0, report.model.norm()));
    }
  }
}

// At a sample the model source's output is a fixed point (the derivatives depend on the
// input through the flapping and the thrust): each pass brings the derivatives the laws
// used closer to those the output it gives would have.  At a leg start of simulation 1,
// where the minimum-jerk reference's jerk steps and the output moves most.
TEST(BacksteppingControllerTest, ModelSourcePassesApproachTheFixedPointOfTheOutput) {
  const std::vector<std::string> leg_start = {"controller.derivatives=model", "duration_s=15", "events=[]"};
  const Scenario flown = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), leg_start);
  const auto pilot = MakeScenarioController(flown, "backstepping");
  const SimulationResult result = Fly(flown, *pilot);
  ASSERT_FALSE(result.diverged);
  const double t = 15.0;
  std::vector<double> gaps;
  for (const int passes : {1, 2, 3, 4}) {
    std::vector<std::string> overrides = leg_start;
    overrides.push_back("controller.gains.backstepping.model_source_passes=" + std::to_string(passes));
    const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), overrides);
    const auto made = MakeScenarioController(s, "backstepping");
    const auto& controller = static_cast<const BacksteppingController&>(*made);
    const ReferenceSample r = s.reference->Evaluate(t);
    const StateVector& x = result.final_state;
    const InternalVector& z = result.final_internal;
    const InputVector output = controller.Output(t, x, z, r).cwiseMax(-1.0).cwiseMin(1.0);
    const auto used = controller.Evaluate(x, z, r).model_derivatives;
    const auto with_output = controller.Evaluate(x, z, r, &output).model_derivatives;
    gaps.push_back((used - with_output).norm());
  }
  EXPECT_GT(gaps[0], 1e-3);  // one pass: the filter source's output, far from the fixed point
  for (size_t i = 1; i < gaps.size(); ++i) EXPECT_LT(gaps[i], 0.5 * gaps[i - 1]) << i + 1 << " passes";
}

// A controller built from the shipped gains, for guard tests.
std::unique_ptr<BacksteppingController> Shipped(const std::vector<std::string>& overrides = {}) {
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), overrides);
  auto made = MakeScenarioController(s, "backstepping");
  return std::unique_ptr<BacksteppingController>(static_cast<BacksteppingController*>(made.release()));
}

TEST(BacksteppingControllerTest, GuardsHoldOnSingularStates) {
  const auto controller = Shipped();
  const ReferenceSample r = SquareReference(SquareReference::Options{}).Evaluate(0.0);
  StateVector x = StateVector::Zero();
  x(plant::state::kDown) = -10.0;
  InternalVector z = controller->InitialInternalState(x, r);
  const double g = 9.81, floor_fraction = 0.3;

  // Thrust direction near horizontal: roll 88 degrees.  Everything stays finite and the
  // thrust keeps its floor.
  StateVector rolled = x;
  rolled(plant::state::kRoll) = 88.0 * M_PI / 180.0;
  const BacksteppingController::Evaluation e_rolled = controller->Evaluate(rolled, z, r);
  EXPECT_TRUE(controller->Output(0.0, rolled, z, r).allFinite());
  EXPECT_TRUE(std::isfinite(e_rolled.alpha_r.norm()) && std::isfinite(e_rolled.alpha_psi));
  EXPECT_GE(e_rolled.thrust, floor_fraction * z(0) * g * 0.999);
  // Pitch 89.9 degrees (the Euler singularity): still finite.
  StateVector pitched = x;
  pitched(plant::state::kPitch) = 89.9 * M_PI / 180.0;
  EXPECT_TRUE(controller->Output(0.0, pitched, z, r).allFinite());

  // Non-positive thrust demand: far above the reference and falling fast.
  StateVector high = x;
  high(plant::state::kDown) = -40.0;
  high(plant::state::kVDown) = -10.0;
  const BacksteppingController::Evaluation e_high = controller->Evaluate(high, z, r);
  EXPECT_GE(e_high.thrust, floor_fraction * z(0) * g * 0.999);
  EXPECT_TRUE(controller->Output(0.0, high, z, r).allFinite());

  // Mass estimate at its minimum with a law pushing it lower: projection holds it.
  StateVector climbing = x;
  climbing(plant::state::kDown) = -20.0;  // 10 m above the reference: delta_z < 0
  InternalVector at_min = z;
  at_min(0) = controller->settings().min_mass_estimate_kg;
  InternalVector z_dot;
  controller->InternalDerivative(0.0, climbing, at_min, r, InputVector::Zero(), &z_dot);
  EXPECT_GE(z_dot(0), 0.0);

  // Saturated cyclic: the rate and velocity networks do not grow (anti-windup).
  StateVector spinning = x;
  spinning(plant::state::kRollRate) = 2.0;
  InputVector saturated = InputVector::Zero();
  saturated(plant::input::kDeltaLat) = 1.0;
  controller->InternalDerivative(0.0, spinning, z, r, saturated, &z_dot);
  EXPECT_LE(z_dot(1), 0.0);
  EXPECT_LE(z_dot(2), 0.0);
  InternalVector free_dot;
  controller->InternalDerivative(0.0, spinning, z, r, InputVector::Zero(), &free_dot);
  EXPECT_GT(free_dot(2), 0.0);  // without saturation Gamma_hat_2 would grow
}

TEST(BacksteppingControllerTest, InvalidSettingsAreRejected) {
  const BacksteppingSettings good = Shipped()->settings();
  EXPECT_NO_THROW(BacksteppingController{good});
  auto rejects = [&](auto change) {
    BacksteppingSettings s = good;
    change(&s);
    EXPECT_THROW(BacksteppingController{s}, InputError);
  };
  rejects([](BacksteppingSettings* s) { s->parameters(bs::parameter::kFlappingLonGain) = 0.0; });
  rejects([](BacksteppingSettings* s) { s->parameters(bs::parameter::kYawRateCommandGain) = 0.0; });
  rejects([](BacksteppingSettings* s) { s->parameters(bs::parameter::kHubHeight) = -0.1; });
  rejects([](BacksteppingSettings* s) { s->min_mass_estimate_kg = 0.0; });
  rejects([](BacksteppingSettings* s) { s->initial_mass_estimate_kg = 0.1; });
  rejects([](BacksteppingSettings* s) { s->filter_r.natural_frequency_rad_s = 0.0; });
  rejects([](BacksteppingSettings* s) {
    s->networks = NetworkKind::kFullWeights;
    s->derivatives = DerivativeSource::kAnalytic;
  });
  // Bad gains in a scenario name the file and key.
  try {
    Shipped({"controller.gains.backstepping.k_z=-1"});
    MakeScenarioController(
        LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"controller.gains.backstepping.k_z=-1"}),
        "backstepping");
    ADD_FAILURE() << "negative k_z accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.gains.backstepping.k_z"), std::string::npos) << e.what();
  }
  for (const char* passes : {"0", "2.5", "11"}) {
    try {
      Shipped({std::string("controller.gains.backstepping.model_source_passes=") + passes});
      ADD_FAILURE() << passes << " passes accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("model_source_passes: " + std::string(passes) + " is not a whole number"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace heli
