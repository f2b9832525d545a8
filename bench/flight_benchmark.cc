// The flight library's steps (flight/), its double and float builds side by side, against
// the budgets of issue 22 (docs/flight.md):
//   BM_FlightControllerStep/<controller>/<precision>  one control sample of
//       flight::ControllerStep: the output, its saturation and the internal states
//       advanced over the 10 ms period (2 RK4 steps), over the true states of a 20 s flight
//       of simulation 1 (each controller from its own reset, cycled through the flight);
//       the controllers are tests/support/flight_laws.h's variants, as the allocation test's
//   BM_FlightEkfPredict/<precision>      one IMU prediction of flight::InsEkf in hover
//   BM_FlightEkfPredictGnss/<precision>  one prediction plus one GNSS fix (position and
//       velocity updates), the fix valid now
//
//   build/bin/heli_bench --benchmark_filter=BM_Flight --benchmark_repetitions=5
//                        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "flight/control/controller_step.h"
#include "flight/estimation/ins_ekf.h"
#include "runtime/scenario/scenario.h"
#include "tests/support/flight_laws.h"

namespace heli {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kImuStep_s = 0.01;

// One control sample after another of the variant's laws over the states of the flight,
// from the reset again at its end.
template <typename Scalar>
void BM_ControllerStep(benchmark::State& state, const testing::FlightLawsVariant& v) {
  const Scenario s = testing::VariantScenario(v);
  const std::unique_ptr<flight::ControllerLaws<Scalar>> laws = testing::MakeFlightLaws<Scalar>(s, v);
  std::vector<flight::State<Scalar>> states;
  for (const StateVector& x : testing::Simulation1FlownStates()) states.push_back(x.cast<Scalar>());
  const flight::StepOptions options;
  flight::ControllerStep<Scalar> step(*laws, options);
  const testing::ScenarioReference reference(*s.reference);
  const flight::Reference<Scalar> r0 = s.reference->Evaluate(0.0).Cast<Scalar>();
  flight::Input<Scalar> output, command;
  size_t k = states.size();
  for (auto _ : state) {
    if (k == states.size()) {
      k = 0;
      step.Reset(states[0], r0);
    }
    const flight::Status status = step.Step(k * options.period_s, states[k], reference, &output, &command);
    if (!flight::Ok(status)) state.SkipWithError(flight::StatusName(status));
    benchmark::DoNotOptimize(command.data());
    ++k;
  }
}

template <typename Scalar>
std::unique_ptr<flight::InsEkf<Scalar>> HoveringFilter() {
  InsEkfOptions options;
  options.gravity_mps2 = kGravity;
  auto filter = std::make_unique<flight::InsEkf<Scalar>>(options);
  flight::EkfInitialState<Scalar> init;
  init.position_ned_m = flight::Vector3<Scalar>(0, 0, -10);
  init.covariance =
      flight::InitialCovariance<Scalar>(options, flight::Vector3<Scalar>(2, 2, 4),
                                        flight::Vector3<Scalar>::Constant(Scalar(0.1)), Scalar(0.05), Scalar(0.1));
  filter->Initialize(init);
  return filter;
}

template <typename Scalar>
flight::ImuSample<Scalar> Hover(double t) {
  flight::ImuSample<Scalar> imu;
  imu.time_s = t;
  imu.gyro_rad_s.setZero();
  imu.accel_mps2 = flight::Vector3<Scalar>(0, 0, Scalar(-kGravity));
  return imu;
}

template <typename Scalar>
void BM_EkfPredict(benchmark::State& state) {
  const auto filter = HoveringFilter<Scalar>();
  long long k = 0;
  for (auto _ : state) {
    filter->ProcessImu(Hover<Scalar>(++k * kImuStep_s));
    benchmark::DoNotOptimize(filter->covariance().data());
  }
}

template <typename Scalar>
void BM_EkfPredictGnss(benchmark::State& state) {
  const auto filter = HoveringFilter<Scalar>();
  flight::GnssSample<Scalar> fix;
  fix.position_ned_m = flight::Vector3<Scalar>(0, 0, -10);
  long long k = 0;
  for (auto _ : state) {
    const double t = ++k * kImuStep_s;
    filter->ProcessImu(Hover<Scalar>(t));
    fix.time_s = t;
    filter->ProcessGnss(fix);
    benchmark::DoNotOptimize(filter->covariance().data());
  }
}

// Registered by name (a template cannot go through BENCHMARK_CAPTURE's token pasting),
// each pair double then float so that they print side by side.
const bool kRegistered = [] {
  for (const testing::FlightLawsVariant& v : testing::FlightLawsVariants()) {
    const std::string name = "BM_FlightControllerStep/" + v.Name();
    benchmark::RegisterBenchmark((name + "/double").c_str(), BM_ControllerStep<double>, v);
    benchmark::RegisterBenchmark((name + "/float").c_str(), BM_ControllerStep<float>, v);
  }
  benchmark::RegisterBenchmark("BM_FlightEkfPredict/double", BM_EkfPredict<double>);
  benchmark::RegisterBenchmark("BM_FlightEkfPredict/float", BM_EkfPredict<float>);
  benchmark::RegisterBenchmark("BM_FlightEkfPredictGnss/double", BM_EkfPredictGnss<double>);
  benchmark::RegisterBenchmark("BM_FlightEkfPredictGnss/float", BM_EkfPredictGnss<float>);
  return true;
}();

}  // namespace
}  // namespace heli
