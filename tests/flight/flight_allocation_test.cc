// The flight library allocates nothing after its initialisation: every heap allocation of
// this binary is counted (the global operator new and, outside the sanitizer build, malloc
// itself), and thousands of steps of every controller (tests/support/flight_laws.h's
// variants) and of the state estimator, in double and float, must count zero.
//
// The inputs are real: the states of a closed-loop flight of simulation 1 and the
// reference it followed (for the controllers), and the simulated typical sensors on an
// analytic manoeuvre (for the estimator), all made before the counting starts.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "flight/control/controller_step.h"
#include "flight/estimation/state_estimator.h"
#include "runtime/estimation/flight_samples.h"
#include "runtime/estimation/ins_ekf.h"
#include "runtime/estimation/sensors.h"
#include "runtime/scenario/scenario.h"
#include "runtime/scenario/sensor_files.h"
#include "tests/support/flight_laws.h"
#include "tests/support/manoeuvre_truth.h"
#include "tests/support/sanitizer_build.h"
#include "tests/support/source_paths.h"

namespace {

std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void Count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

// The replacements below pair malloc with free on purpose (GCC 12 flags the pairing it
// sees through them).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// Every allocation of the program passes here.  The sanitizers intercept malloc
// themselves: there only operator new is counted.
#if !defined(HELI_SANITIZE_BUILD)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* malloc(std::size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  Count();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Count();
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
}  // extern "C"
#endif

void* operator new(std::size_t size) {
  Count();
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  Count();
  void* p = nullptr;
  if (posix_memalign(&p, static_cast<std::size_t>(alignment), size) != 0) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size, std::align_val_t alignment) { return operator new(size, alignment); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace heli {
namespace {

using testing::SourcePath;

// Counts the allocations of the calls in its lifetime.
class AllocationCounter {
 public:
  AllocationCounter() {
    allocations = 0;
    counting = true;
  }
  ~AllocationCounter() { counting = false; }
  long count() const { return allocations.load(); }
};

template <typename Scalar>
long StepAllocations(const flight::ControllerLaws<Scalar>& laws, const std::vector<StateVector>& states,
                     const ReferenceTrajectory& reference, int* steps) {
  flight::StepOptions options;
  flight::ControllerStep<Scalar> step(laws, options);
  const testing::ScenarioReference source(reference);
  EXPECT_TRUE(flight::Ok(step.Reset(states[0].cast<Scalar>(), reference.Evaluate(0.0).Cast<Scalar>())));
  flight::Input<Scalar> output, command;
  AllocationCounter counter;
  for (size_t k = 0; k < states.size(); ++k) {
    const flight::Status status = step.Step(k * options.period_s, states[k].cast<Scalar>(), source, &output, &command);
    if (!flight::Ok(status)) {
      ADD_FAILURE() << laws.name() << ": " << flight::StatusName(status) << " at step " << k;
      break;
    }
    ++*steps;
  }
  return counter.count();
}

TEST(FlightAllocationTest, ControllerStepsAllocateNothing) {
  const std::vector<StateVector>& flown = testing::Simulation1FlownStates();
  ASSERT_GE(flown.size(), 2000u);
  // The sanitizer build, where a step of the model source's laws takes milliseconds, steps
  // the first 5 s of the flight.
  const std::vector<StateVector> states(flown.begin(), testing::kSanitizerBuild ? flown.begin() + 500 : flown.end());
  for (const testing::FlightLawsVariant& v : testing::FlightLawsVariants()) {
    const Scenario s = testing::VariantScenario(v);
    int steps = 0;
    const long counted = StepAllocations(*testing::MakeFlightLaws<double>(s, v), states, *s.reference, &steps) +
                         StepAllocations(*testing::MakeFlightLaws<float>(s, v), states, *s.reference, &steps);
    std::printf("%-34s: %ld allocations in %d steps (double and float)\n", v.Name().c_str(), counted, steps);
    EXPECT_EQ(steps, 2 * static_cast<int>(states.size())) << v.Name();
    EXPECT_EQ(counted, 0) << v.Name() << ": " << counted << " allocations in " << steps << " steps";
  }
}

template <typename Scalar>
long EstimatorAllocations(const std::vector<std::vector<Measurement>>& samples, const ParameterVector& design,
                          const InsEkfOptions& ekf, const StateVector& start, int* steps) {
  flight::StateEstimatorOptions options;
  options.ekf = ekf;
  options.output_time_constant_s = 0.25;
  options.observer_parameters = design;
  const auto estimator = std::make_unique<flight::StateEstimator<Scalar>>(options, start.cast<Scalar>());
  flight::EkfInitialState<Scalar> initial;
  initial.position_ned_m = start.segment<3>(plant::state::kNorth).cast<Scalar>();
  initial.velocity_ned_mps = start.segment<3>(plant::state::kVNorth).cast<Scalar>();
  initial.euler_rad = start.segment<3>(plant::state::kRoll).cast<Scalar>();
  initial.covariance =
      InitialCovariance(ekf, Eigen::Vector3d::Constant(0.5), Eigen::Vector3d::Constant(0.1), 0.02, 0.05).cast<Scalar>();
  EXPECT_TRUE(flight::Ok(estimator->Initialize(initial)));
  flight::State<Scalar> estimate;
  flight::InnovationReports<Scalar> reports;
  const flight::Input<Scalar> command = flight::Input<Scalar>::Zero();
  AllocationCounter counter;
  for (const std::vector<Measurement>& sample : samples) {
    estimator->BeginSample();
    for (const Measurement& m : sample) {
      const flight::Status status = ProcessMeasurement(m, estimator.get(), &reports);
      if (!flight::Ok(status)) ADD_FAILURE() << flight::StatusName(status);
    }
    estimator->EndSample(command, &estimate);
    ++*steps;
  }
  return counter.count();
}

TEST(FlightAllocationTest, EstimatorStepsAllocateNothing) {
  const SensorOptions sensors = LoadSensorOptionsFile(SourcePath("params/sensors/typical_small_helicopter.yaml"));
  const double gravity = 9.80665;
  SensorSuite suite(sensors, gravity);
  const testing::ManoeuvreTruth truth;
  std::vector<std::vector<Measurement>> samples;
  for (int k = 0; k <= 3000; ++k) {  // 30 s at 100 Hz: 150 GNSS fixes, 1500 baro, 300 heading
    const testing::TruthSample x = truth.At(k * 0.01);
    samples.emplace_back();
    suite.Sample(k * 0.01, x.x, x.x_dot, &samples.back());
  }
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1.yaml"));
  const InsEkfOptions ekf = EstimatorOptionsFor(sensors, gravity);
  int steps = 0;
  const long counted = EstimatorAllocations<double>(samples, s.design_parameters.values, ekf, truth.At(0.0).x, &steps) +
                       EstimatorAllocations<float>(samples, s.design_parameters.values, ekf, truth.At(0.0).x, &steps);
  std::printf("state estimator (EKF, output stage, rotor observer): %ld allocations in %d samples (double and float)\n",
              counted, steps);
  EXPECT_EQ(counted, 0);
  EXPECT_EQ(steps, 2 * 3001);
}

TEST(FlightAllocationTest, TheCounterCountsWhatAllocates) {
  // The check itself: an allocation made while counting is seen.
  AllocationCounter counter;
  std::vector<double>* v = new std::vector<double>(1000);
  Eigen::VectorXd dynamic(100);
  dynamic.setZero();
  const long counted = counter.count();
  delete v;
  EXPECT_GE(counted, 2);
}

}  // namespace
}  // namespace heli
