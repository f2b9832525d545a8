#include "flight/estimation/rotor_state_observer.h"

#include "flight/inflow.h"
#include "flight/rk4.h"
#include "generated/helicopter/dynamics_hoisted.h"

namespace heli {
namespace flight {

namespace st = plant::state;

template <typename Scalar>
RotorStateObserver<Scalar>::RotorStateObserver(const Parameters<double>& design, const State<Scalar>& start)
    : design_(design.cast<Scalar>()), induced_velocity_(Scalar(HoverInducedVelocity(design))) {
  for (int i = 0; i < kNumStates; ++i) states_(i) = start(kPlantIndex[i]);
  last_rates_ = start.template segment<3>(st::kRollRate);
}

template <typename Scalar>
State<Scalar> RotorStateObserver<Scalar>::Complete(const State<Scalar>& estimate) const {
  State<Scalar> x = estimate;
  for (int i = 0; i < kNumStates; ++i) x(kPlantIndex[i]) = states_(i);
  return x;
}

template <typename Scalar>
void RotorStateObserver<Scalar>::Advance(const State<Scalar>& estimate, const Input<Scalar>& command, double dt,
                                         int substeps) {
  const Wind<Scalar> calm = Wind<Scalar>::Zero();  // the rotor-state rows do not depend on the wind either
  State<Scalar> x = Complete(estimate);
  const Vector3<Scalar> rates_now = estimate.template segment<3>(st::kRollRate), rates_then = last_rates_;
  // The attitude is held over the stages (only the rates and rotor states move): its
  // trigonometry once per advance, the values Dynamics computes at every stage.
  const Eigen::Matrix<Scalar, 6, 1> attitude_trig = AttitudeTrig<Scalar>(x);
  auto derivative = [&](double t, const Vector& s) {
    x.template segment<3>(st::kRollRate) = rates_then + (rates_now - rates_then) * Scalar(t / dt);
    for (int i = 0; i < kNumStates; ++i) x(kPlantIndex[i]) = s(i);
    const State<Scalar> f =
        gen::helicopter::DynamicsHoisted<Scalar>(x, command, design_, calm, induced_velocity_, attitude_trig);
    Vector s_dot;
    for (int i = 0; i < kNumStates; ++i) s_dot(i) = f(kPlantIndex[i]);
    return s_dot;
  };
  const double h = dt / substeps;
  for (int k = 0; k < substeps; ++k) states_ = Rk4Step(derivative, k * h, states_, h);
  last_rates_ = rates_now;
}

template class RotorStateObserver<double>;
template class RotorStateObserver<float>;

}  // namespace flight
}  // namespace heli
