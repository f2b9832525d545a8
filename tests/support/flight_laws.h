// The flight library's controller laws (flight/control) built from the scenarios' controllers,
// and the true states of a closed-loop flight to step them through: the setup the
// allocation test (tests/flight/flight_allocation_test.cc) and the flight benchmarks
// (bench/flight_benchmark.cc) share.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "flight/control/backstepping.h"
#include "flight/control/controller.h"
#include "flight/control/pid.h"
#include "flight/control/reference.h"
#include "runtime/common/errors.h"
#include "runtime/control/backstepping_controller.h"
#include "runtime/control/pid_controller.h"
#include "runtime/scenario/scenario.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace testing {

// A scenario's reference as the flight library reads it.
class ScenarioReference final : public flight::ReferenceSource {
 public:
  explicit ScenarioReference(const ReferenceTrajectory& r) : r_(r) {}
  ReferenceSample At(double t) const override { return r_.Evaluate(t); }

 private:
  const ReferenceTrajectory& r_;
};

// A controller as the flight library flies it: the scenario controller `controller` with the
// derivative source `derivatives` and the mass estimator `mass_estimator` (lyapunov: the
// paper's law, simulation 1's gains; force_balance: the realistic preset's gains, which fly it).
struct FlightLawsVariant {
  std::string controller, derivatives, mass_estimator;

  // pid, backstepping_<derivatives> or full_weights_<derivatives>, with _force_balance for
  // that mass estimator.
  std::string Name() const {
    if (controller == "pid") return "pid";
    const std::string base = controller == "backstepping_full_weights" ? "full_weights" : "backstepping";
    return base + "_" + derivatives + (mass_estimator == "force_balance" ? "_force_balance" : "");
  }
};

// Every shipped law with each derivative source and mass estimator the presets fly.
inline const std::vector<FlightLawsVariant>& FlightLawsVariants() {
  static const std::vector<FlightLawsVariant> variants = {{"pid", "filter", "lyapunov"},
                                                          {"backstepping", "filter", "lyapunov"},
                                                          {"backstepping", "analytic", "lyapunov"},
                                                          {"backstepping", "model", "lyapunov"},
                                                          {"backstepping", "filter", "force_balance"},
                                                          {"backstepping", "model", "force_balance"},
                                                          {"backstepping_full_weights", "filter", "lyapunov"}};
  return variants;
}

// The scenario whose gains the variant flies, with its derivative source.
inline Scenario VariantScenario(const FlightLawsVariant& v) {
  const std::string file =
      v.mass_estimator == "force_balance" ? "scenarios/simulation_1_realistic.yaml" : "scenarios/simulation_1.yaml";
  return LoadScenario(SourcePath(file), {"controller.derivatives=" + v.derivatives});
}

// The variant's laws in `Scalar`: flight::Pid or flight::Backstepping with the gains of the
// scenario's controller, as the controller registry builds them.
template <typename Scalar>
std::unique_ptr<flight::ControllerLaws<Scalar>> MakeFlightLaws(const Scenario& s, const FlightLawsVariant& v) {
  const std::unique_ptr<Controller> made = MakeScenarioController(s, v.controller);
  if (const auto* pid = dynamic_cast<const PidController*>(made.get())) {
    return std::make_unique<flight::Pid<Scalar>>(pid->gains(), s.simulation.input_limit);
  }
  const auto* backstepping = dynamic_cast<const BacksteppingController*>(made.get());
  if (backstepping == nullptr) throw InputError(v.controller + ": not a flight-library controller");
  const bool force_balance = backstepping->settings().mass_estimator == flight::MassEstimator::kForceBalance;
  if (force_balance != (v.mass_estimator == "force_balance")) {
    throw InputError(v.Name() + ": the scenario's gains have another mass estimator");
  }
  return std::make_unique<flight::Backstepping<Scalar>>(backstepping->settings());
}

// The true states of 20 s of simulation 1 flown by the backstepping controller, one per
// control sample (the log's state columns).
inline const std::vector<StateVector>& Simulation1FlownStates() {
  class StateRecorder final : public FlightRecorder {
   public:
    void Record(const std::vector<double>& row) override {
      StateVector x;
      for (int i = 0; i < kNumStates; ++i) x(i) = row[1 + i];  // after the time column
      states.push_back(x);
    }
    std::vector<StateVector> states;
  };
  static const std::vector<StateVector> states = [] {
    const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"duration_s=20"});
    StateRecorder recorder;
    SimulateScenario(s, *MakeScenarioController(s, "backstepping"), &recorder);
    return recorder.states;
  }();
  return states;
}

}  // namespace testing
}  // namespace heli
