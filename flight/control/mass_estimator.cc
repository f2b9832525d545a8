#include "flight/control/mass_estimator.h"

#include <algorithm>
#include <cmath>

namespace heli {
namespace flight {
namespace {

// kMean, kVariance: the windowed information matrix of phi, [R_mm, R_mw] with R_ww in kRww.
enum : int { kForce = 0, kSensitivity, kVelocity, kMean, kVariance, kPmm, kPmw, kPww, kWind, kFilteredWind, kRww };
static_assert(kWind == kForceBalanceWindEstimate && kRww + 1 == kForceBalanceStates, "layout");
// s0 of the frozen-mass wind step [N s/m]: below it the force barely sees the wind.
constexpr double kMinSensitivity = 0.1;

}  // namespace

template <typename Scalar>
typename ForceBalanceEstimator<Scalar>::State ForceBalanceEstimator<Scalar>::InitialState(Scalar v_down, Scalar force,
                                                                                          Scalar sensitivity) const {
  State s;
  const Scalar g(options_.gravity_mps2);
  s << force, sensitivity, v_down, g * g, -g * sensitivity, Scalar(std::pow(options_.initial_mass_std_kg, 2)),
      Scalar(0), Scalar(std::pow(options_.initial_wind_std_mps, 2)), Scalar(0), Scalar(0), sensitivity * sensitivity;
  return s;
}

template <typename Scalar>
Scalar ForceBalanceEstimator<Scalar>::Excitation(const State& s) const {
  // The sine of the angle between the two regressors over the window: 0 when phi keeps one
  // direction (hover, level flight at constant speed), where a mass cannot be told from a
  // wind; it grows when the climb acceleration or the thrust's wind sensitivity (which
  // changes with airspeed) varies.
  using std::sqrt;
  const Scalar rmm = s(kMean), rmw = s(kVariance), rww = s(kRww);
  if (!(rmm > Scalar(0) && rww > Scalar(0))) return Scalar(0);
  return sqrt(std::max(Scalar(1) - rmw * rmw / (rmm * rww), Scalar(0)));
}

template <typename Scalar>
typename ForceBalanceEstimator<Scalar>::Rates ForceBalanceEstimator<Scalar>::Derivative(const State& s, Scalar v_down,
                                                                                        Scalar force,
                                                                                        Scalar sensitivity, Scalar mass,
                                                                                        State* s_dot) const {
  const ForceBalanceOptions& o = options_;
  const Scalar tau(o.filter_time_constant_s), window(o.excitation_time_constant_s), g(o.gravity_mps2);
  const Scalar a_f = (v_down - s(kVelocity)) / tau;  // filtered acceleration, down positive
  (*s_dot)(kForce) = (force - s(kForce)) / tau;
  (*s_dot)(kSensitivity) = (sensitivity - s(kSensitivity)) / tau;
  (*s_dot)(kVelocity) = a_f;
  const Eigen::Matrix<Scalar, 2, 1> phi(g - a_f, -s(kSensitivity));
  (*s_dot)(kMean) = (phi(0) * phi(0) - s(kMean)) / window;
  (*s_dot)(kVariance) = (phi(0) * phi(1) - s(kVariance)) / window;
  (*s_dot)(kRww) = (phi(1) * phi(1) - s(kRww)) / window;
  (*s_dot)(kFilteredWind) = (s(kWind) - s(kFilteredWind)) / tau;
  s_dot->template segment<4>(kPmm).setZero();

  Rates rates;
  rates.excitation = Excitation(s);
  rates.adapting = rates.excitation >= Scalar(o.excitation_threshold);
  // F_f holds F at the filtered wind estimate: moved to the current one to first order.
  const Scalar error = s(kForce) + s(kSensitivity) * (s(kWind) - s(kFilteredWind)) - mass * (g - a_f);
  if (!rates.adapting) {
    const Scalar s_f = s(kSensitivity);
    const Scalar s0(kMinSensitivity);
    (*s_dot)(kWind) = -Scalar(o.wind_gain_per_s) * error * s_f / (s_f * s_f + s0 * s0);
    return rates;
  }
  // Normalised least squares: the gain's rate is bounded by adaptation_rate_per_s whatever the
  // regressor's size (the integration stays stable, the update scale-free).
  const Scalar rate(o.adaptation_rate_per_s), sigma(o.force_noise_n);
  Eigen::Matrix<Scalar, 2, 2> P;
  P << s(kPmm), s(kPmw), s(kPmw), s(kPww);
  const Scalar normaliser = sigma * sigma + phi.dot(P * phi);
  const Eigen::Matrix<Scalar, 2, 1> gain = rate * P * phi / normaliser;
  rates.mass_kg_per_s = gain(0) * error;
  (*s_dot)(kWind) = gain(1) * error;
  // Forgetting while both variances stay below their start (no wind-up).
  const Scalar max_mass_std(o.max_mass_std_kg), initial_wind_std(o.initial_wind_std_mps);
  const bool below_cap = s(kPmm) < max_mass_std * max_mass_std && s(kPww) < initial_wind_std * initial_wind_std;
  const Scalar beta = below_cap ? Scalar(o.forgetting_per_s) : Scalar(0);
  const Eigen::Matrix<Scalar, 2, 2> P_dot = beta * P - rate * P * phi * phi.transpose() * P / normaliser;
  (*s_dot)(kPmm) = P_dot(0, 0);
  (*s_dot)(kPmw) = P_dot(0, 1);
  (*s_dot)(kPww) = P_dot(1, 1);
  return rates;
}

template class ForceBalanceEstimator<double>;
template class ForceBalanceEstimator<float>;

}  // namespace flight
}  // namespace heli
