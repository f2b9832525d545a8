// The rotor states no helicopter measures - main-rotor flapping (a, b), stabilizer-bar
// flapping (c, d) and the heading-hold gyro's integrator - estimated by running their
// equations of the generated plant model with the design parameters, driven by the
// controller's own (saturated) commands and the estimated body rates.
//
// Why an open-loop model observer: these five equations are linear and stable in the
// rotor states (poles -1/tau_m, -1/tau_s, and the gyro integrator driven by the measured
// yaw rate), so the estimate converges to the model's response from any start, at the
// rotor's own rates (tau_m = 0.05 s, tau_s = 0.25 s by default); the flapping itself is not
// observable from the gyros at those frequencies well enough to correct it through a
// noisy rate derivative.  What the observer cannot know - the actuators' lag and delay,
// design-parameter errors - shows as estimation error, which the log reports beside the
// truth.  docs/estimator.md.  Flight library: templated on Scalar, no allocation.
#pragma once

#include <Eigen/Core>

#include "flight/types.h"

namespace heli {
namespace flight {

// flap_lon, flap_lat, flybar_lon, flybar_lat, yaw_gyro_integral: their indices in the plant state.
inline constexpr int kRotorObserverStates = 5;
inline constexpr int kRotorObserverPlantIndex[kRotorObserverStates] = {
    plant::state::kFlapLon, plant::state::kFlapLat, plant::state::kFlybarLon, plant::state::kFlybarLat,
    plant::state::kYawGyroIntegral};

template <typename Scalar>
class RotorStateObserver {
 public:
  static constexpr int kNumStates = kRotorObserverStates;
  static constexpr const int (&kPlantIndex)[kNumStates] = kRotorObserverPlantIndex;
  using Vector = Eigen::Matrix<Scalar, kNumStates, 1>;

  // `design`: what the controller believes; the rotor states and body rates of `start`
  // start the observer.
  RotorStateObserver(const Parameters<double>& design, const State<Scalar>& start);

  // At a sample: advances over the `dt` seconds since the last one, with `command` (the
  // one sent at the last sample) held and the body rates going linearly from the last
  // estimate's to `estimate`'s, in `substeps` RK4 steps.  Integrating the period that has
  // just passed, with both ends of the rates known, avoids the half-period lag of
  // holding the sampled rates over the period ahead.
  void Advance(const State<Scalar>& estimate, const Input<Scalar>& command, double dt, int substeps);

  // `estimate` with its rotor states replaced by the observer's.
  State<Scalar> Complete(const State<Scalar>& estimate) const;

  const Vector& states() const { return states_; }

 private:
  Parameters<Scalar> design_;
  Scalar induced_velocity_;  // any value: the rotor-state rows do not depend on it
  Vector states_;
  Vector3<Scalar> last_rates_;  // body rates of the last estimate
};

extern template class RotorStateObserver<double>;
extern template class RotorStateObserver<float>;

}  // namespace flight
}  // namespace heli
