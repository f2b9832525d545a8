// The mass apart from the vertical wind: least squares on the vertical force balance, the
// mass adapted only while the data can tell a mass from a wind.
//
// With F(w) the upward force the controller's full model gives at the acting input in a
// vertical wind w (down positive, m/s; rotor thrust through the inflow, its tilt and every
// drag; F does not depend on the mass) and a the vertical acceleration (down positive), the
// helicopter obeys F(w) = m (g - a).  An updraft or a downdraft is what changes the rotor's
// thrust at a given collective in this helicopter (a 5 m/s updraft is some 70 % of the
// weight), so the disturbance is estimated as the wind the model is missing, not as a force:
// its effect then depends on the collective and the climb rate as the rotor's does.
//
// Both sides pass through the same first-order filter (time constant tau), so that no
// acceleration is differentiated: a_f = (v_down - v_f) / tau with tau v_f_dot = v_down - v_f,
// tau F_f_dot = F(w_hat) - F_f, tau S_f_dot = dF/dw - S_f, tau w_f_dot = w_hat - w_f.  With
// e = F_f + S_f (w_hat - w_f) - m_hat (g - a_f) (F_f moved to the current wind estimate) and
// phi = [g - a_f, -S_f], theta = [m, w] follows by continuous-time least squares with
// forgetting,
//
//   theta_dot = r P phi e / n,  P_dot = beta P - r P phi phi^T P / n,  n = sigma^2 + phi^T P phi
//
// (normalised: the rate r bounds the update's speed whatever the regressor's size).
//
// In hover (and in level flight at constant speed) phi keeps one direction and a mass change
// cannot be told from a wind change; there the mass is frozen and w alone follows e
// (w_dot = -k_w e S_f / (S_f^2 + s0^2), a Newton step of rate k_w), and P neither forgets nor
// learns.  The excitation condition: over the excitation window (a first-order average of
// phi phi^T, R), the sine of the angle between the two regressors,
// sqrt(1 - R_mw^2 / (R_mm R_ww)), at least excitation_threshold.  It is 0 while phi keeps its
// direction and grows when the climb acceleration varies or when the thrust's sensitivity
// to the vertical wind does (it changes with the airspeed, the mass's regressor does not).
// Not in the paper; docs/backstepping.md gives what it achieves and where it falls short.
//
// Flight library: templated on Scalar, fixed-size, no allocation, no exceptions.  The
// options' table and their validation are on the ground side (runtime/control/mass_estimator.h).
#pragma once

#include <Eigen/Core>

namespace heli {
namespace flight {

struct ForceBalanceOptions {
  double filter_time_constant_s = 0.1;      // tau of the force and velocity filters
  double excitation_time_constant_s = 1.5;  // window of the information matrix R
  double excitation_threshold = 0.03;       // sine of the regressors' angle [1] for the mass to adapt
  double forgetting_per_s = 1.0;            // beta, while adapting
  double force_noise_n = 1.0;               // sigma, the scale of e [N]
  double adaptation_rate_per_s = 5.0;       // r
  double wind_gain_per_s = 2.0;             // k_w, while the mass is frozen
  double initial_mass_std_kg = 0.2;         // P(0) = diag(std_m^2, std_w^2): the take-off mass is weighed
  double initial_wind_std_mps = 2.0;
  double max_mass_std_kg = 1.0;  // forgetting stops when P_mm reaches std^2
  double gravity_mps2 = 9.81;
};

// [F_f, S_f, v_f, R_mm, R_mw, P_mm, P_mw, P_ww, w_hat, w_hat_f, R_ww]; R the windowed
// information matrix of phi.  The same layout for every Scalar.
inline constexpr int kForceBalanceStates = 11;
inline constexpr int kForceBalanceWindEstimate = 8;

template <typename Scalar>
class ForceBalanceEstimator {
 public:
  static constexpr int kNumStates = kForceBalanceStates;
  static constexpr int kWindEstimate = kForceBalanceWindEstimate;
  using State = Eigen::Matrix<Scalar, kNumStates, 1>;

  explicit ForceBalanceEstimator(const ForceBalanceOptions& options) : options_(options) {}

  // Filters at rest on v_down [m/s], force [N] and its wind sensitivity [N s/m], no wind.
  State InitialState(Scalar v_down, Scalar force, Scalar sensitivity) const;

  struct Rates {
    Scalar mass_kg_per_s = Scalar(0);
    bool adapting = false;          // the excitation condition holds
    Scalar excitation = Scalar(0);  // sine of the angle between the regressors over the window [1]
  };
  // d/dt of the estimator's states (w_hat among them) and of the mass at the current
  // measurement: v_down [m/s], the model's force F(w_hat) [N] and dF/dw [N s/m].
  Rates Derivative(const State& state, Scalar v_down, Scalar force, Scalar sensitivity, Scalar mass,
                   State* state_dot) const;
  // The excitation measure and condition at `state` (for the log).
  Scalar Excitation(const State& state) const;

  const ForceBalanceOptions& options() const { return options_; }

 private:
  ForceBalanceOptions options_;
};

extern template class ForceBalanceEstimator<double>;
extern template class ForceBalanceEstimator<float>;

}  // namespace flight
}  // namespace heli
