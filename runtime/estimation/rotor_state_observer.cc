#include "runtime/estimation/rotor_state_observer.h"

#include "flight/rk4.h"
#include "generated/helicopter/dynamics.h"
#include "runtime/model/plant_model.h"

namespace heli {

namespace st = plant::state;

const int RotorStateObserver::kPlantIndex[kNumStates] = {st::kFlapLon, st::kFlapLat, st::kFlybarLon, st::kFlybarLat,
                                                         st::kYawGyroIntegral};

RotorStateObserver::RotorStateObserver(const ParameterVector& design, const StateVector& start)
    : design_(design), induced_velocity_(HoverInducedVelocity(design)) {
  for (int i = 0; i < kNumStates; ++i) states_(i) = start(kPlantIndex[i]);
  last_rates_ = start.segment<3>(st::kRollRate);
}

StateVector RotorStateObserver::Complete(const StateVector& estimate) const {
  StateVector x = estimate;
  for (int i = 0; i < kNumStates; ++i) x(kPlantIndex[i]) = states_(i);
  return x;
}

void RotorStateObserver::Advance(const StateVector& estimate, const InputVector& command, double dt, int substeps) {
  using Vector = Eigen::Matrix<double, kNumStates, 1>;
  const WindVector calm = WindVector::Zero();  // the rotor-state rows do not depend on the wind either
  StateVector x = Complete(estimate);
  const Eigen::Vector3d rates_now = estimate.segment<3>(st::kRollRate), rates_then = last_rates_;
  auto derivative = [&](double t, const Vector& s) {
    x.segment<3>(st::kRollRate) = rates_then + (rates_now - rates_then) * (t / dt);
    for (int i = 0; i < kNumStates; ++i) x(kPlantIndex[i]) = s(i);
    const StateVector f = gen::helicopter::Dynamics<double>(x, command, design_, calm, induced_velocity_);
    Vector s_dot;
    for (int i = 0; i < kNumStates; ++i) s_dot(i) = f(kPlantIndex[i]);
    return s_dot;
  };
  const double h = dt / substeps;
  for (int k = 0; k < substeps; ++k) states_ = Rk4Step(derivative, k * h, states_, h);
  last_rates_ = rates_now;
}

}  // namespace heli
