#include "flight/control/backstepping.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "flight/angles.h"
#include "generated/backstepping/given_networks_filter_law.h"
#include "generated/backstepping/inputs_for_rate_derivatives.h"
#include "generated/backstepping/least_parameter_analytic_law.h"
#include "generated/backstepping/least_parameter_filter_law.h"
#include "generated/backstepping/network_activations.h"
#include "generated/backstepping/rate_derivatives_for_inputs.h"
#include "generated/backstepping/virtual_control_jacobians.h"
#include "generated/helicopter/dynamics_hoisted.h"
#include "generated/helicopter/model_info.h"

namespace heli {
namespace flight {
namespace {

namespace st = plant::state;
namespace kp = bs::parameter;

namespace err = bs::error;                               // tracking errors (all three laws)
namespace lp = bs::inputs_for_rate_derivatives::inputs;  // delta_lat, delta_lon, delta_ped

// Every layout fits the controller's fixed-capacity internal vector.
static_assert(BacksteppingStateLayout(NetworkKind::kLeastParameter, DerivativeSource::kModel,
                                      MassEstimator::kForceBalance)
                          .size() <= kMaxControllerStates &&
                  BacksteppingStateLayout(NetworkKind::kFullWeights, DerivativeSource::kModel,
                                          MassEstimator::kForceBalance)
                          .size() <= kMaxControllerStates,
              "the internal states fit an InternalState");

// A tolerance or step in the Scalar's precision: the double value (the one the paper
// scenarios' logs are pinned with), or the float one.
template <typename Scalar>
constexpr double ForPrecision(double in_double, double in_float) {
  return sizeof(Scalar) < sizeof(double) ? in_float : in_double;
}

// A near-singular (I - G) of the analytic rate equation falls back to G = 0.
constexpr double kMinRateSolveDeterminant = 1e-3;
// Model source: alpha_V_ddot (in alpha_R's derivative) is the central difference of the
// model's alpha_V_dot along the trajectory over +-this step [s] (the flapping modes are
// about 50 ms: the truncation error is ~1e-6 relative).  The same step in float: its
// rounding error (~1e-7 / 1e-4) stays below the truncation of any longer step (measured on
// simulation_2_realistic: 1e-4 s within 0.1 % of double's position RMS, 1e-3 s 7 % off,
// 1e-2 s five times the error; docs/flight.md).
constexpr double kModelAlphaVDdotStep_s = 1e-4;
// Model source: the collective is found on the full model by secant iterations from the
// design model's inversion (first step, tolerance relative to the weight, iteration cap).
constexpr double kCollectiveSecantStep = 0.01;
template <typename Scalar>
constexpr double CollectiveForceTolerance() {
  return ForPrecision<Scalar>(1e-10, 1e-5);
}
constexpr int kMaxCollectiveIterations = 10;
// The design model's inflow Newton iteration stops below this step [m/s].
template <typename Scalar>
constexpr double InflowStepTolerance_mps() {
  return ForPrecision<Scalar>(1e-12, 1e-5);
}
// Force-balance mass estimator: dF/dw by central differences over +-this vertical wind [m/s].
constexpr double kWindSensitivityStep_mps = 0.01;

// Records the first failure.
void Fail(Status* status, Status failure) {
  if (Ok(*status)) *status = failure;
}

}  // namespace

const char* BacksteppingSettingsProblem(const BacksteppingSettings& s) {
  const ControllerParameters& k = s.parameters;
  if (!(s.networks == NetworkKind::kLeastParameter || s.derivatives == DerivativeSource::kFilter)) {
    return "the full-weight networks take their derivatives from the command filters (controller.derivatives: filter)";
  }
  if (!(k(kp::kFlappingLonGain) != 0.0 && k(kp::kFlappingLatGain) != 0.0)) {
    return "the design model's flapping gains must not be zero (no cyclic authority)";
  }
  if (!(k(kp::kYawGyroProportional) * k(kp::kYawRateCommandGain) != 0.0)) {
    return "the design model's pedal authority N_1 K_r must not be zero";
  }
  if (!(k(kp::kHubHeight) >= 0.0 && k(kp::kHubStiffness) + k(kp::kHubHeight) > 0.0)) {
    return "the hub moment k_beta + T H_mr must stay positive (hub_height >= 0, and k_beta or H_mr > 0)";
  }
  if (!(s.min_mass_estimate_kg > 0.0 && s.initial_mass_estimate_kg >= s.min_mass_estimate_kg &&
        s.max_mass_estimate_kg >= s.initial_mass_estimate_kg)) {
    return "need 0 < min_mass_estimate_kg <= initial_mass_estimate_kg <= max_mass_estimate_kg";
  }
  if (!((s.max_gamma_hat.array() > 0.0).all() && (s.initial_gamma_hat.array() >= 0.0).all() &&
        (s.initial_gamma_hat.array() <= s.max_gamma_hat.array()).all())) {
    return "need 0 <= initial_gamma_hat <= max_gamma_hat, max_gamma_hat > 0";
  }
  if (!(k(kp::kMinThrustDirectionCosine) < 1.0 && k(kp::kMinThrustFraction) < 1.0)) {
    return "min_thrust_direction_cosine and min_thrust_fraction must be below 1";
  }
  for (const CommandFilterOptions* f : {&s.filter_v, &s.filter_r, &s.filter_psi}) {
    if (!(f->natural_frequency_rad_s > 0.0 && f->damping > 0.0 && f->magnitude_limit > 0.0 && f->rate_limit > 0.0)) {
      return "command filters need natural frequency, damping and limits > 0";
    }
  }
  if (!(s.thrust_gain_k1 > 0.0 && s.rotor_speed * s.rotor_radius > 0.0 && s.collective_gain != 0.0)) {
    return "the design model needs a turning rotor and a collective linkage";
  }
  if ((s.derivatives == DerivativeSource::kModel || s.disturbance_compensation) &&
      !(s.disturbance_observer_bandwidth_rad_s > 0.0 && s.disturbance_observer_bandwidth_rad_s <= 1e3)) {
    return "disturbance_observer_bandwidth_rad_s must be in (0, 1000]";
  }
  if (!(s.disturbance_compensation_limit_mps2 >= 0.0 && s.disturbance_compensation_limit_mps2 <= 100.0)) {
    return "disturbance_compensation_limit_mps2 must be in [0, 100]";
  }
  if (!(s.model_source_passes >= 1 && s.model_source_passes <= kMaxModelSourcePasses)) {
    return "model_source_passes must be in [1, 10]";
  }
  return nullptr;
}

template <typename Scalar>
Backstepping<Scalar>::Backstepping(const BacksteppingSettings& settings)
    : settings_(settings),
      layout_(settings.networks, settings.derivatives, settings.mass_estimator, settings.disturbance_compensation),
      k_(settings.parameters.cast<Scalar>()),
      design_parameters_(settings.design_parameters.cast<Scalar>()),
      min_mass_(settings.min_mass_estimate_kg),
      max_mass_(settings.max_mass_estimate_kg),
      input_limit_(settings.input_limit),
      max_gamma_hat_(settings.max_gamma_hat.cast<Scalar>()),
      weight_rate_(settings.weight_rate.cast<Scalar>()),
      weight_leakage_(settings.weight_leakage.cast<Scalar>()),
      filter_v_(settings.filter_v),
      filter_r_(settings.filter_r),
      filter_psi_(settings.filter_psi),
      inflow_options_(InflowSolverOptionsFor<Scalar>()) {
  if (BacksteppingSettingsProblem(settings_) != nullptr) status_ = Status::kInvalidConfiguration;
}

template <typename Scalar>
const char* Backstepping<Scalar>::name() const {
  return settings_.networks == NetworkKind::kLeastParameter ? "backstepping" : "backstepping_full_weights";
}

template <typename Scalar>
typename Backstepping<Scalar>::ModelBelief Backstepping<Scalar>::BeliefFrom(const Internal& z) const {
  ModelBelief belief{AdaptiveVector(z), Vector3::Zero(), Scalar(0)};
  if (disturbance_observer()) belief.disturbance_mps2 = z.template segment<3>(layout_.observed_disturbance());
  if (force_balance()) belief.vertical_wind_mps = z(layout_.vertical_wind_estimate());
  return belief;
}

template <typename Scalar>
typename Backstepping<Scalar>::Measured Backstepping<Scalar>::MeasuredVector(const StateVector& x,
                                                                             const ReferenceSample& r) {
  return PickMeasured(x, WrapAngle(Scalar(x(st::kYaw) - r.yaw)));
}

template <typename Scalar>
typename Backstepping<Scalar>::Measured Backstepping<Scalar>::PickMeasured(const StateVector& v, Scalar yaw_error) {
  Measured m;
  for (int i = 0; i < 12; ++i) m(i) = v(st::kNorth + i);
  m(bs::measured::kFlybarLon) = v(st::kFlybarLon);
  m(bs::measured::kFlybarLat) = v(st::kFlybarLat);
  m(bs::measured::kYawGyroIntegral) = v(st::kYawGyroIntegral);
  m(bs::measured::kYawError) = yaw_error;
  return m;
}

template <typename Scalar>
typename Backstepping<Scalar>::ReferenceVector Backstepping<Scalar>::ReferenceArguments(const ReferenceSample& r) {
  ReferenceVector v;
  v << r.position, r.velocity, r.acceleration, r.jerk, r.snap, r.yaw, r.yaw_rate, r.yaw_acceleration, r.yaw_jerk;
  return v;
}

template <typename Scalar>
typename Backstepping<Scalar>::Adaptive Backstepping<Scalar>::AdaptiveVector(const Internal& z) const {
  // The laws see the projected estimates: an integration step may overshoot a bound
  // before the projection of the derivative acts.
  Adaptive a = Adaptive::Zero();
  a(bs::adaptive::kMassEstimate) = std::clamp(z(layout_.mass_estimate()), min_mass_, max_mass_);
  if (settings_.networks == NetworkKind::kLeastParameter) {
    for (int i = 0; i < bs::kNumNetworks; ++i) {
      a(bs::adaptive::kGammaHat1 + i) = std::clamp(z(layout_.gamma_hat(i)), Scalar(0), max_gamma_hat_(i));
    }
  }
  a(bs::adaptive::kHeaveBias) = z(layout_.heave_bias());
  return a;
}

template <typename Scalar>
typename Backstepping<Scalar>::Filtered Backstepping<Scalar>::FilteredVector(const Internal& z) const {
  Filtered v;
  for (int i = 0; i < bs::filtered::kSize; ++i) v(i) = z(layout_.filter_derivative(i));
  return v;
}

template <typename Scalar>
Status Backstepping<Scalar>::InitialInternalState(const StateVector& x0, const ReferenceSample& r0,
                                                  Internal* out) const {
  if (!Ok(status_)) return status_;
  Internal& z = *out;
  z = Internal::Zero(num_internal_states());
  z(layout_.mass_estimate()) = Scalar(settings_.initial_mass_estimate_kg);
  if (settings_.networks == NetworkKind::kLeastParameter) {
    z.template segment<bs::kNumNetworks>(layout_.gamma_hat(0)) = settings_.initial_gamma_hat.cast<Scalar>();
  }
  // Filters start at their commands with zero derivative (reference section 3).
  const Evaluation e = Evaluate(x0, z, r0);
  Status status = e.status;
  namespace vc = bs::virtual_control;
  z(layout_.filter_value(vc::kAlphaVNorth)) = e.alpha_v(0);
  z(layout_.filter_value(vc::kAlphaVEast)) = e.alpha_v(1);
  z(layout_.filter_value(vc::kAlphaRP)) = e.alpha_r(0);
  z(layout_.filter_value(vc::kAlphaRQ)) = e.alpha_r(1);
  z(layout_.filter_value(vc::kAlphaPsi)) = e.alpha_psi;
  if (disturbance_observer()) {
    z.template segment<3>(layout_.observed_velocity()) = x0.template segment<3>(st::kVNorth);  // no disturbance yet
  }
  if (force_balance()) {  // its filters at rest on the first output
    const Evaluation first = Evaluate(x0, z, r0);
    Fail(&status, first.status);
    const InputVector u0 = SaturatedInput(InputsFor(first, x0, BeliefFrom(z), &status));
    const Scalar force = ModelUpwardForce(x0, u0, Scalar(0), &status);
    const Scalar sensitivity = ModelUpwardForceWindSensitivity(x0, u0, Scalar(0), &status);
    z.template segment<ForceBalance::kNumStates>(layout_.mass_estimator().offset) =
        ForceBalance(settings_.force_balance).InitialState(x0(st::kVDown), force, sensitivity);
  }
  return status;
}

template <typename Scalar>
typename Backstepping<Scalar>::Evaluation Backstepping<Scalar>::Evaluate(const StateVector& x, const Internal& z,
                                                                         const ReferenceSample& reference,
                                                                         const InputVector* acting) const {
  return EvaluateHeld(x, nullptr, z, reference, acting);
}

template <typename Scalar>
typename Backstepping<Scalar>::Evaluation Backstepping<Scalar>::EvaluateHeld(const StateVector& x, HeldState* held,
                                                                             const Internal& z,
                                                                             const ReferenceSample& reference,
                                                                             const InputVector* acting,
                                                                             bool rates_only) const {
  const ReferenceSample r = LawReferenceHeld(x, held, z, reference);
  const Measured m = MeasuredVector(x, r);
  const ReferenceVector ref = ReferenceArguments(r);
  const Adaptive adapt = AdaptiveVector(z);
  const Filtered filtered = FilteredVector(z);
  Evaluation e;
  e.measured_velocity = x.template segment<3>(st::kVNorth);
  if (settings_.networks == NetworkKind::kFullWeights) {
    EvaluateFullWeights(m, ref, adapt, filtered, z, &e);
  } else if (settings_.derivatives != DerivativeSource::kModel) {
    EvaluateLeastParameter(m, ref, adapt, filtered, settings_.derivatives, &e, rates_only);
  } else {
    // The filter source's laws give the adaptation rates the arguments move with and, at a
    // sample, the first guess of the input that will act.
    EvaluateLeastParameter(m, ref, adapt, filtered, DerivativeSource::kFilter, &e, rates_only);
    const ModelBelief belief = BeliefFrom(z);
    InputVector input = acting != nullptr ? *acting : SaturatedInput(InputsFor(e, x, belief, &e.status));
    const int passes = acting != nullptr ? 1 : settings_.model_source_passes;
    for (int pass = 0; pass < passes; ++pass) {
      // The adaptive states move as InternalRates moves them: projected, with anti-windup.
      Internal adaptation = e.adaptation;
      Project(z, &adaptation);
      StopWindup(input, &adaptation);
      if (force_balance()) {
        e.force_balance = ForceBalanceStepHeld(x, held, z, input, &e.status);
        adaptation(layout_.mass_estimate()) = e.force_balance->rates.mass_kg_per_s;
      }
      const Filtered model = ModelDerivatives(x, r, belief, filtered, input, adaptation.template head<kNumAdaptive>(),
                                              &e.model_state_derivative, &e.status, held);
      EvaluateLeastParameter(m, ref, adapt, model, DerivativeSource::kFilter, &e, rates_only);
      e.model_derivatives = model;
      // The last pass's input is the caller's to compute (Output does, from e): between
      // samples none is needed.
      if (pass + 1 < passes) input = SaturatedInput(InputsFor(e, x, belief, &e.status));
    }
  }
  Project(z, &e.adaptation);
  return e;
}

template <typename Scalar>
typename Backstepping<Scalar>::ReferenceSample Backstepping<Scalar>::LawReference(const StateVector& x,
                                                                                  const Internal& z,
                                                                                  const ReferenceSample& r) const {
  return LawReferenceHeld(x, nullptr, z, r);
}

template <typename Scalar>
typename Backstepping<Scalar>::ReferenceSample Backstepping<Scalar>::LawReferenceHeld(const StateVector& x,
                                                                                      HeldState* held,
                                                                                      const Internal& z,
                                                                                      const ReferenceSample& r) const {
  if (!settings_.disturbance_compensation) return r;
  // a_ref - d_hat: alpha_V's -m_hat alpha_P_dot then carries +m_hat d_hat.  d_hat_dot is
  // the observer's own rate, w^2 (v - v_hat); its second derivative (the snap's share) is
  // left out: it would need the measured acceleration.
  // The feedforward is bounded (disturbance_compensation_limit_mps2): beyond it, a
  // transient of the estimate (a gust front, an estimator's error) would ask for a tilt the
  // rotor's cyclic cannot give; there its rate is not fed forward either.
  using std::sqrt;
  const Vector2 d_hat = z.template segment<2>(layout_.observed_disturbance());
  const Scalar limit(settings_.disturbance_compensation_limit_mps2), norm = sqrt(d_hat.squaredNorm());
  ReferenceSample compensated = r;
  if (norm <= limit) {
    compensated.acceleration.template head<2>() -= d_hat;
    compensated.jerk.template head<2>() -=
        DisturbanceEstimateRate(x, z, held != nullptr ? held->thrust_axis : ThrustAxis(x)).template head<2>();
  } else {
    compensated.acceleration.template head<2>() -= (limit / norm) * d_hat;
  }
  return compensated;
}

template <typename Scalar>
void Backstepping<Scalar>::Project(const Internal& z, Internal* adaptation) const {
  // Projection: the adaptation stops at the bounds.
  auto project = [](Scalar value, Scalar lower, Scalar upper, Scalar* rate) {
    if ((value <= lower && *rate < Scalar(0)) || (value >= upper && *rate > Scalar(0))) *rate = Scalar(0);
  };
  const int mass = layout_.mass_estimate();
  project(z(mass), min_mass_, max_mass_, &(*adaptation)(mass));
  if (settings_.networks == NetworkKind::kLeastParameter) {
    for (int i = 0; i < bs::kNumNetworks; ++i) {
      const int gamma = layout_.gamma_hat(i);
      project(z(gamma), Scalar(0), max_gamma_hat_(i), &(*adaptation)(gamma));
    }
  }
}

template <typename Scalar>
typename Backstepping<Scalar>::ArgumentVector Backstepping<Scalar>::ArgumentRates(const StateVector& x_dot,
                                                                                  const ReferenceSample& r,
                                                                                  const Adaptive& adaptation_rate) {
  const Measured m_dot = PickMeasured(x_dot, x_dot(st::kYaw) - r.yaw_rate);
  ReferenceVector ref_dot;
  ref_dot << r.velocity, r.acceleration, r.jerk, r.snap, Vector3::Zero(), r.yaw_rate, r.yaw_acceleration, r.yaw_jerk,
      Scalar(0);  // nothing depends on the snap or the heading jerk at this depth
  ArgumentVector rates;
  rates << m_dot, ref_dot, adaptation_rate;
  return rates;
}

template <typename Scalar>
typename Backstepping<Scalar>::Filtered Backstepping<Scalar>::AlongArguments(
    const Measured& m, const ReferenceVector& ref, const Adaptive& adapt, const Filtered& filtered,
    const ArgumentVector& rates, const Vector2* used_alpha_v_ddot, const Vector2* alpha_v_dot) const {
  Eigen::Matrix<Scalar, 2, kNumArguments> d_alpha_v, d_alpha_v_dot;
  Eigen::Matrix<Scalar, 2, kNumArguments + 2> d_alpha_r;
  Eigen::Matrix<Scalar, 1, kNumArguments> d_alpha_psi;
  bs::VirtualControlJacobians<Scalar>(m, ref, adapt, filtered, k_, alpha_v_dot != nullptr ? nullptr : &d_alpha_v,
                                      used_alpha_v_ddot != nullptr ? nullptr : &d_alpha_v_dot, &d_alpha_r,
                                      &d_alpha_psi);
  const Vector2 signal_dot = used_alpha_v_ddot != nullptr ? *used_alpha_v_ddot : Vector2(d_alpha_v_dot * rates);
  Filtered along;
  along << (alpha_v_dot != nullptr ? *alpha_v_dot : Vector2(d_alpha_v * rates)),
      d_alpha_r.template leftCols<kNumArguments>() * rates + d_alpha_r.template rightCols<2>() * signal_dot,
      (d_alpha_psi * rates)(0);
  return along;
}

template <typename Scalar>
typename Backstepping<Scalar>::StateVector Backstepping<Scalar>::SolvedModel(const Parameters<Scalar>& p,
                                                                             ModelPoint* point, const InputVector& u,
                                                                             Scalar vertical_wind_mps,
                                                                             Status* status) const {
  Wind<Scalar> wind = Wind<Scalar>::Zero();
  wind(plant::wind::kWindDown) = vertical_wind_mps;
  const InflowSolution<Scalar> inflow =
      SolveInflowHoisted<Scalar>(point->x, u, p, wind, point->trig, point->inflow, inflow_options_);
  if (inflow.converged) {
    point->inflow = inflow.induced_velocity;
  } else {
    Fail(status, Status::kInflowNotConverged);
  }
  return gen::helicopter::DynamicsHoisted<Scalar>(point->x, u, p, wind, inflow.induced_velocity, point->trig);
}

template <typename Scalar>
typename Backstepping<Scalar>::StateVector Backstepping<Scalar>::ModelStateDerivative(
    const StateVector& x, const ModelBelief& belief, const InputVector& input, Status* status,
    const Scalar* inflow_start, Scalar* inflow, const Eigen::Matrix<Scalar, 6, 1>* trig) const {
  // f(x_hat, u, p_design) with the mass the controller believes, its heave-bias force (down
  // positive, as in the heave law), the observed disturbance acceleration and the estimated
  // vertical wind (no other wind).
  Parameters<Scalar> p = design_parameters_;
  const Scalar mass = belief.adapt(bs::adaptive::kMassEstimate);
  p(plant::parameter::kMass) = mass;
  const Scalar start = inflow_start != nullptr ? *inflow_start : HoverInducedVelocity(p);
  ModelPoint point = trig != nullptr ? ModelPoint(x, *trig, start) : ModelPoint(x, start);
  StateVector x_dot = SolvedModel(p, &point, input, belief.vertical_wind_mps, status);
  if (inflow != nullptr) *inflow = point.inflow;
  x_dot(st::kVDown) += belief.adapt(bs::adaptive::kHeaveBias) / mass;
  x_dot.template segment<3>(st::kVNorth) += belief.disturbance_mps2;
  return x_dot;
}

template <typename Scalar>
typename Backstepping<Scalar>::Vector2 Backstepping<Scalar>::ModelAlphaVDot(
    const StateVector& x, const ReferenceSample& r, const ModelBelief& belief, const InputVector& input,
    const Adaptive& adaptation_rate, Status* status, const Scalar* inflow_start) const {
  return AlphaVDotAlong(
      MeasuredVector(x, r), ReferenceArguments(r), belief.adapt,
      ArgumentRates(ModelStateDerivative(x, belief, input, status, inflow_start), r, adaptation_rate));
}

template <typename Scalar>
typename Backstepping<Scalar>::Vector2 Backstepping<Scalar>::AlphaVDotAlong(const Measured& m,
                                                                            const ReferenceVector& ref,
                                                                            const Adaptive& adapt,
                                                                            const ArgumentVector& rates) const {
  // alpha_V does not depend on `filtered`.
  Eigen::Matrix<Scalar, 2, kNumArguments> d_alpha_v;
  bs::VirtualControlJacobians<Scalar>(m, ref, adapt, Filtered::Zero(), k_, &d_alpha_v);
  return d_alpha_v * rates;
}

template <typename Scalar>
typename Backstepping<Scalar>::Vector2 Backstepping<Scalar>::ModelAlphaVDdot(
    const StateVector& x, const StateVector& x_dot, const ReferenceSample& r, const ModelBelief& belief,
    const Filtered& filtered, const InputVector& input, const Adaptive& adaptation_rate, Status* status,
    const Scalar* inflow_at_x) const {
  auto along = [&](Scalar dt) {
    ReferenceSample later = r;  // the reference's Taylor expansion to its snap
    later.position += dt * r.velocity;
    later.velocity += dt * r.acceleration;
    later.acceleration += dt * r.jerk;
    later.jerk += dt * r.snap;
    later.yaw += dt * r.yaw_rate;
    later.yaw_rate += dt * r.yaw_acceleration;
    later.yaw_acceleration += dt * r.yaw_jerk;
    const ModelBelief moved{belief.adapt + dt * adaptation_rate, belief.disturbance_mps2, belief.vertical_wind_mps};
    const StateVector x_moved = x + dt * x_dot;
    // The adaptation rates there (they move fast while the mass adapts), as InternalRates
    // would have them.
    Evaluation laws;
    EvaluateLeastParameter(MeasuredVector(x_moved, later), ReferenceArguments(later), moved.adapt, filtered,
                           DerivativeSource::kFilter, &laws, /*rates_only=*/true);
    Internal rates = laws.adaptation;
    Project(Internal(moved.adapt), &rates);
    StopWindup(input, &rates);
    if (force_balance()) {  // the estimator's rates are held over the difference
      rates(layout_.mass_estimate()) = adaptation_rate(bs::adaptive::kMassEstimate);
    }
    // The inflow there differs from x's by dt times its rate: x's solution is the start.
    return ModelAlphaVDot(x_moved, later, moved, input, rates.template head<kNumAdaptive>(), status, inflow_at_x);
  };
  const Scalar step(kModelAlphaVDdotStep_s);
  const Vector2 ahead = along(step), behind = along(-step);
  return (ahead - behind) / (Scalar(2) * step);
}

template <typename Scalar>
typename Backstepping<Scalar>::Filtered Backstepping<Scalar>::ModelDerivatives(
    const StateVector& x, const ReferenceSample& r, const ModelBelief& belief, const Filtered& filtered,
    const InputVector& input, const Adaptive& adaptation_rate, StateVector* model_state_derivative, Status* status,
    HeldState* held) const {
  const Adaptive& adapt = belief.adapt;
  Scalar inflow;  // x's, the start of the solves at its neighbours
  // Over a period (held) the solve at x starts from its last stage's solution.
  const Scalar* start = held != nullptr && held->have_model_inflow ? &held->model_inflow : nullptr;
  const StateVector x_dot =
      ModelStateDerivative(x, belief, input, status, start, &inflow, held != nullptr ? &held->trig : nullptr);
  if (held != nullptr) {
    held->model_inflow = inflow;
    held->have_model_inflow = true;
  }
  if (model_state_derivative != nullptr) *model_state_derivative = x_dot;
  const ArgumentVector rates = ArgumentRates(x_dot, r, adaptation_rate);
  const Measured m = MeasuredVector(x, r);
  const ReferenceVector ref = ReferenceArguments(r);
  // alpha_R is built on the model's alpha_V_dot.
  const Vector2 alpha_v_dot = AlphaVDotAlong(m, ref, adapt, rates);
  Filtered used = Filtered::Zero();
  used.template head<2>() = alpha_v_dot;
  const Vector2 alpha_v_ddot = ModelAlphaVDdot(x, x_dot, r, belief, filtered, input, adaptation_rate, status, &inflow);
  return AlongArguments(m, ref, adapt, used, rates, &alpha_v_ddot, &alpha_v_dot);
}

template <typename Scalar>
void Backstepping<Scalar>::EvaluateLeastParameter(const Measured& m, const ReferenceVector& ref, const Adaptive& adapt,
                                                  const Filtered& filtered, DerivativeSource laws,
                                                  Evaluation* evaluation, bool rates_only) const {
  Evaluation& e = *evaluation;
  Vector3 rate_command;
  Adaptive adaptation;
  if (laws == DerivativeSource::kFilter) {
    if (rates_only) {
      bs::LeastParameterFilterLaw<Scalar>(m, ref, adapt, filtered, k_, nullptr, nullptr, &e.alpha_v, &e.alpha_r,
                                          &e.alpha_psi, nullptr, &adaptation);
      e.adaptation = adaptation;
      return;
    }
    bs::LeastParameterFilterLaw<Scalar>(m, ref, adapt, filtered, k_, &e.thrust, &e.thrust_demand, &e.alpha_v,
                                        &e.alpha_r, &e.alpha_psi, &rate_command, &adaptation, &e.errors,
                                        &e.network_norms);
    e.omega_dot = rate_command;
  } else {
    Vector3 offset, feedback;
    Matrix3 gain;
    bs::LeastParameterAnalyticLaw<Scalar>(m, ref, adapt, k_, &e.thrust, &e.thrust_demand, &e.alpha_v, &e.alpha_v_dot,
                                          &e.alpha_r, &e.alpha_psi, &offset, &gain, &feedback, &adaptation, &e.errors,
                                          &e.network_norms);
    ResolveAnalyticRates(m, offset, gain, feedback, &e);
  }
  e.adaptation = adaptation;
  if (laws == DerivativeSource::kFilter) {
    e.lat_lon_ped = bs::InputsForRateDerivatives<Scalar>(m, e.thrust, e.omega_dot, k_);
  }
}

template <typename Scalar>
void Backstepping<Scalar>::ResolveAnalyticRates(const Measured& m, const Vector3& offset, const Matrix3& gain,
                                                const Vector3& feedback, Evaluation* evaluation) const {
  using std::abs;
  Evaluation& e = *evaluation;
  // omega_dot = alpha_dot + feedback with alpha_dot = a0 + G omega_dot.
  const Matrix3 system = Matrix3::Identity() - gain;
  const Vector3 rhs = offset + feedback;
  e.rate_solve_determinant = system.determinant();
  e.omega_dot = abs(e.rate_solve_determinant) > Scalar(kMinRateSolveDeterminant)
                    ? Vector3(system.partialPivLu().solve(rhs))
                    : rhs;
  e.lat_lon_ped = bs::InputsForRateDerivatives<Scalar>(m, e.thrust, e.omega_dot, k_);
  // Saturated channel: its rate derivatives are those its saturated inputs give; the
  // other rows of (I - G) omega_dot = rhs are solved again with them.
  const Scalar limit = input_limit_;
  const bool cyclic = abs(e.lat_lon_ped(lp::kDeltaLat)) > limit || abs(e.lat_lon_ped(lp::kDeltaLon)) > limit;
  const bool pedal = abs(e.lat_lon_ped(lp::kDeltaPed)) > limit;
  if (cyclic || pedal) {
    const Vector3 achievable =
        bs::RateDerivativesForInputs<Scalar>(m, e.thrust, e.lat_lon_ped.cwiseMax(-limit).cwiseMin(limit), k_);
    if (cyclic && !pedal) {
      e.omega_dot.template head<2>() = achievable.template head<2>();
      e.omega_dot(2) = (rhs(2) + gain(2, 0) * e.omega_dot(0) + gain(2, 1) * e.omega_dot(1)) / system(2, 2);
    } else if (pedal && !cyclic) {
      e.omega_dot(2) = achievable(2);
      e.omega_dot.template head<2>() = system.template topLeftCorner<2, 2>().partialPivLu().solve(
          rhs.template head<2>() + gain.template topRightCorner<2, 1>() * e.omega_dot(2));
    } else {
      e.omega_dot = achievable;
    }
    const Vector3 resolved = bs::InputsForRateDerivatives<Scalar>(m, e.thrust, e.omega_dot, k_);
    if (!cyclic) e.lat_lon_ped.template head<2>() = resolved.template head<2>();
    if (!pedal) e.lat_lon_ped(2) = resolved(2);
  }
}

template <typename Scalar>
void Backstepping<Scalar>::EvaluateFullWeights(const Measured& m, const ReferenceVector& ref, const Adaptive& adapt,
                                               const Filtered& filtered, const Internal& z,
                                               Evaluation* evaluation) const {
  Evaluation& e = *evaluation;
  Vector3 rate_command;
  // Classical networks: outputs W_hat^T H, every weight adapted.
  Eigen::Matrix<Scalar, bs::kNumNodes[0], 1> h1;
  Eigen::Matrix<Scalar, bs::kNumNodes[1], 1> h2;
  Eigen::Matrix<Scalar, bs::kNumNodes[2], 1> h3;
  Eigen::Matrix<Scalar, bs::kNumNodes[3], 1> h4;
  bs::NetworkActivations<Scalar>(m, ref, k_, &h1, &h2, &h3, &h4);
  const Scalar* h[bs::kNumNetworks] = {h1.data(), h2.data(), h3.data(), h4.data()};
  Eigen::Matrix<Scalar, bs::network_output::kSize, 1> outputs =
      Eigen::Matrix<Scalar, bs::network_output::kSize, 1>::Zero();
  int column = 0;
  for (int i = 0; i < bs::kNumNetworks; ++i) {
    for (int o = 0; o < bs::kNetworkOutputs[i]; ++o, ++column) {
      for (int j = 0; j < bs::kNumNodes[i]; ++j) {
        outputs(column) += z(layout_.weights(i).offset + j * bs::kNetworkOutputs[i] + o) * h[i][j];
      }
    }
  }
  Scalar mass_dot = Scalar(0), heave_bias_dot = Scalar(0);
  bs::GivenNetworksFilterLaw<Scalar>(m, ref, adapt, filtered, outputs, k_, &e.thrust, &e.thrust_demand, &e.alpha_v,
                                     &e.alpha_r, &e.alpha_psi, &rate_command, &mass_dot, &heave_bias_dot, &e.errors);
  e.omega_dot = rate_command;
  e.lat_lon_ped = bs::InputsForRateDerivatives<Scalar>(m, e.thrust, e.omega_dot, k_);
  e.network_norms << h1.squaredNorm(), h2.squaredNorm(), h3.squaredNorm(), h4.squaredNorm();
  // W_dot = rate (H e^T - leakage W) with e_1 = V_e, e_2 = w_e, e_3 = delta_z, e_4 = r_e.
  const Scalar network_errors[bs::kNumNetworks][2] = {
      {e.errors(err::kErrorVelocityNorth), e.errors(err::kErrorVelocityEast)},
      {e.errors(err::kErrorRateP), e.errors(err::kErrorRateQ)},
      {e.errors(err::kErrorHeave), Scalar(0)},
      {e.errors(err::kErrorYawRate), Scalar(0)}};
  e.adaptation = Internal::Zero(layout_.adaptive().size);
  e.adaptation(layout_.mass_estimate()) = mass_dot;
  e.adaptation(layout_.heave_bias()) = heave_bias_dot;
  for (int i = 0; i < bs::kNumNetworks; ++i) {
    for (int j = 0; j < bs::kNumNodes[i]; ++j) {
      for (int o = 0; o < bs::kNetworkOutputs[i]; ++o) {
        const int w = layout_.weights(i).offset + j * bs::kNetworkOutputs[i] + o;
        e.adaptation(w) = weight_rate_(i) * (h[i][j] * network_errors[i][o] - weight_leakage_(i) * z(w));
      }
    }
  }
}

template <typename Scalar>
Scalar Backstepping<Scalar>::CollectiveForThrust(Scalar thrust, const Vector3& body_velocity) const {
  using std::abs;
  using std::sqrt;
  // Momentum inflow at this thrust: 2 rho A v sqrt(u^2 + v^2 + (w - v)^2 + eps^2) = T, by Newton.
  const Scalar radius(settings_.rotor_radius);
  const Scalar area = Scalar(kPi) * radius * radius;
  const Scalar eps2(gen::helicopter::kAirspeedSmoothing * gen::helicopter::kAirspeedSmoothing);
  const Scalar u = body_velocity(0), v = body_velocity(1), w = body_velocity(2);
  const Scalar c = Scalar(2) * Scalar(settings_.air_density) * area;
  const Scalar tolerance(InflowStepTolerance_mps<Scalar>());
  Scalar vi = sqrt(abs(thrust) / c) * (thrust < Scalar(0) ? Scalar(-1) : Scalar(1));
  for (int it = 0; it < 30; ++it) {
    const Scalar s = sqrt(u * u + v * v + (w - vi) * (w - vi) + eps2);
    const Scalar residual = c * vi * s - thrust;
    const Scalar slope = c * (s - vi * (w - vi) / s);
    if (!(slope > Scalar(0))) break;  // vortex-ring state: keep the last iterate
    const Scalar step = residual / slope;
    vi -= step;
    if (abs(step) < tolerance) break;
  }
  // (8), (10), (11): T = k1 (w + (2/3) Omega R theta_col - v_i), theta_col = K_col K_a delta + theta_col0.
  const Scalar theta = (thrust / Scalar(settings_.thrust_gain_k1) - w + vi) /
                       (Scalar(2.0 / 3.0) * Scalar(settings_.rotor_speed) * radius);
  return (theta - Scalar(settings_.collective_offset)) / Scalar(settings_.collective_gain);
}

template <typename Scalar>
typename Backstepping<Scalar>::InputVector Backstepping<Scalar>::InputsFor(const Evaluation& e, const StateVector& x,
                                                                           const ModelBelief& belief,
                                                                           Status* status) const {
  using std::cos;
  // Body velocity from the measured NED velocity (the wind is not known).
  const Scalar phi = x(st::kRoll), theta = x(st::kPitch), psi = x(st::kYaw);
  const Matrix3 R =
      (Eigen::AngleAxis<Scalar>(psi, Vector3::UnitZ()) * Eigen::AngleAxis<Scalar>(theta, Vector3::UnitY()) *
       Eigen::AngleAxis<Scalar>(phi, Vector3::UnitX()))
          .toRotationMatrix();
  // Body air velocity: the measured NED velocity less the estimated vertical wind (the
  // horizontal wind is not known).
  const Vector3 body_velocity =
      R.transpose() * (x.template segment<3>(st::kVNorth) - Vector3(Scalar(0), Scalar(0), belief.vertical_wind_mps));
  InputVector u;
  // The collective follows the raw heave demand: the thrust floor guards only the
  // divisions of the other laws (in an updraft the demand is below it, even negative).
  u << e.lat_lon_ped(lp::kDeltaLat), e.lat_lon_ped(lp::kDeltaLon), CollectiveForThrust(e.thrust_demand, body_velocity),
      e.lat_lon_ped(lp::kDeltaPed);
  if (settings_.derivatives == DerivativeSource::kModel) {
    const Scalar r33 = cos(phi) * cos(theta);
    u(plant::input::kDeltaCol) = ModelCollective(e.thrust_demand * r33, x, belief, u, status);
  }
  return u;
}

template <typename Scalar>
Scalar Backstepping<Scalar>::ModelCollective(Scalar upward_force, const StateVector& x, const ModelBelief& belief,
                                             InputVector u, Status* status) const {
  using std::abs;
  // Secant iterations on the collective, from the design model's inversion: the full
  // model's upward force (rotor thrust, its tilt and every drag, in the estimated vertical
  // wind; not the heave-bias force or the observed disturbance, which the heave law itself
  // compensates) equals the heave law's T R33.
  const Scalar mass = belief.adapt(bs::adaptive::kMassEstimate), g = k_(kp::kGravity);
  ModelPoint point = DesignPoint(x);  // each iteration's inflow starts from the last one's
  auto residual = [&](Scalar collective) {
    u(plant::input::kDeltaCol) = collective;
    return ModelUpwardForce(&point, u, belief.vertical_wind_mps, status) - upward_force;
  };
  const Scalar tolerance(CollectiveForceTolerance<Scalar>());
  Scalar previous = u(plant::input::kDeltaCol), current = previous + Scalar(kCollectiveSecantStep);
  Scalar previous_residual = residual(previous);
  Scalar previous_inflow = point.inflow;
  Scalar current_residual = residual(current);
  for (int it = 0; it < kMaxCollectiveIterations; ++it) {
    const Scalar slope = (current_residual - previous_residual) / (current - previous);
    if (!(abs(slope) > Scalar(0)) || abs(current_residual) <= tolerance * (mass * g)) break;
    const Scalar next = current - current_residual / slope;
    // The inflow is nearly linear in the collective over a secant step: the line through
    // the last two solutions starts the next solve.
    const Scalar current_inflow = point.inflow;
    point.inflow = current_inflow + (current_inflow - previous_inflow) * ((next - current) / (current - previous));
    previous = current;
    previous_residual = current_residual;
    previous_inflow = current_inflow;
    current = next;
    current_residual = residual(current);
  }
  return current;
}

template <typename Scalar>
Status Backstepping<Scalar>::Output(const StateVector& x, const Internal& z, const ReferenceSample& r,
                                    InputVector* u) const {
  if (!Ok(status_)) return status_;
  const Evaluation e = Evaluate(x, z, r);
  Status status = e.status;
  *u = InputsFor(e, x, BeliefFrom(z), &status);
  return status;
}

template <typename Scalar>
Status Backstepping<Scalar>::InternalDerivative(const StateVector& x, const Internal& z, const ReferenceSample& r,
                                                const InputVector& applied, Internal* z_dot) const {
  if (!Ok(status_)) return status_;
  const Evaluation e = EvaluateHeld(x, nullptr, z, r, &applied, /*rates_only=*/true);
  Status status = e.status;
  InternalRates(e, x, z, applied, z_dot, &status);
  return status;
}

template <typename Scalar>
Status Backstepping<Scalar>::InternalDerivativeInPeriod(const StateVector& x, const Internal& z,
                                                        const ReferenceSample& r, const InputVector& applied,
                                                        PeriodMemory<Scalar>* memory, Internal* z_dot) const {
  if (!Ok(status_)) return status_;
  HeldState held = memory->filled ? HeldState(*memory) : HeldState(x);
  const Evaluation e = EvaluateHeld(x, &held, z, r, &applied, /*rates_only=*/true);
  Status status = e.status;
  InternalRatesHeld(e, x, &held, z, applied, z_dot, &status);
  held.Store(memory);
  return status;
}

template <typename Scalar>
Status Backstepping<Scalar>::OutputAndDerivative(const StateVector& x, const Internal& z, const ReferenceSample& r,
                                                 Scalar input_limit, InputVector* u, Internal* z_dot) const {
  // The model source's laws depend on the input acting; the other sources' do not, and
  // their evaluation at the sample serves both.
  if (settings_.derivatives == DerivativeSource::kModel || !Ok(status_)) {
    return ControllerLaws<Scalar>::OutputAndDerivative(x, z, r, input_limit, u, z_dot);
  }
  const Evaluation e = Evaluate(x, z, r);
  Status status = e.status;
  *u = InputsFor(e, x, BeliefFrom(z), &status);
  InternalRates(e, x, z, this->Saturate(*u, input_limit), z_dot, &status);
  return status;
}

template <typename Scalar>
void Backstepping<Scalar>::InternalRates(const Evaluation& e, const StateVector& x, const Internal& z,
                                         const InputVector& applied, Internal* z_dot, Status* status) const {
  InternalRatesHeld(e, x, nullptr, z, applied, z_dot, status);
}

template <typename Scalar>
void Backstepping<Scalar>::InternalRatesHeld(const Evaluation& e, const StateVector& x, HeldState* held,
                                             const Internal& z, const InputVector& applied, Internal* z_dot,
                                             Status* status) const {
  z_dot->resize(layout_.size());
  Internal adaptation = e.adaptation;
  StopWindup(applied, &adaptation);
  z_dot->head(layout_.adaptive().size) = adaptation;
  const Scalar inputs[5] = {e.alpha_v(0), e.alpha_v(1), e.alpha_r(0), e.alpha_r(1), e.alpha_psi};
  const CommandFilter<Scalar>* filters[5] = {&filter_v_, &filter_v_, &filter_r_, &filter_r_, &filter_psi_};
  for (int i = 0; i < 5; ++i) {
    const int value = layout_.filter_value(i), derivative = layout_.filter_derivative(i);
    filters[i]->Derivative(inputs[i], z(value), z(derivative), &(*z_dot)(value), &(*z_dot)(derivative));
  }
  if (disturbance_observer()) {
    // v_hat_dot = f_v(x, u) + D d_hat + 2 w (v - v_hat), d_hat_dot = w^2 D^-1 (v - v_hat):
    // the disturbance the model misses (wind first), critically damped at w.  With the model
    // source f_v is the full model's (its f holds d_hat already) and D = I: d_hat is the
    // NED acceleration.  Otherwise f_v is the design model's translational dynamics at the
    // collective acting and D = [e_north, e_east, -thrust axis]: d_hat is the horizontal
    // acceleration and a specific-force error along the thrust axis, so that the thrust
    // the design model misses (a vertical gust through the rotor) is not taken, tilted, for
    // a horizontal disturbance.
    const int v_hat = layout_.observed_velocity(), d_hat = layout_.observed_disturbance();
    const Scalar w(settings_.disturbance_observer_bandwidth_rad_s);
    const Vector3 innovation = e.measured_velocity - z.template segment<3>(v_hat);
    const bool ned = settings_.derivatives == DerivativeSource::kModel;
    const Vector3 axis = ned               ? Vector3(Vector3::UnitZ())
                         : held != nullptr ? held->thrust_axis
                                           : ThrustAxis(x);  // D = I needs no axis
    if (ned) {
      z_dot->template segment<3>(v_hat) =
          e.model_state_derivative.template segment<3>(st::kVNorth) + Scalar(2) * w * innovation;
    } else {
      const Vector3 estimate = z.template segment<3>(d_hat);
      const Vector3 disturbance(estimate(0) - estimate(2) * axis(0), estimate(1) - estimate(2) * axis(1),
                                -estimate(2) * axis(2));
      z_dot->template segment<3>(v_hat) =
          DesignModelAcceleration(x, z, applied, axis) + disturbance + Scalar(2) * w * innovation;
    }
    z_dot->template segment<3>(d_hat) = DisturbanceEstimateRate(x, z, axis);
  }
  if (force_balance()) {
    // The model source's evaluation holds the step at the input its last pass acted with:
    // between samples that is `applied`.
    const bool evaluated = e.force_balance && e.force_balance->input == applied;
    ApplyForceBalance(evaluated ? *e.force_balance : ForceBalanceStepHeld(x, held, z, applied, status), z, z_dot);
  }
}

template <typename Scalar>
typename Backstepping<Scalar>::Vector3 Backstepping<Scalar>::ThrustAxis(const StateVector& x) {
  return ThrustAxisFrom(AttitudeTrig<Scalar>(x));
}

template <typename Scalar>
typename Backstepping<Scalar>::Vector3 Backstepping<Scalar>::ThrustAxisFrom(const Eigen::Matrix<Scalar, 6, 1>& trig) {
  const Scalar cos_phi = trig(0), sin_phi = trig(1), cos_theta = trig(2), sin_theta = trig(3), cos_psi = trig(4),
               sin_psi = trig(5);
  return Vector3(cos_phi * sin_theta * cos_psi + sin_phi * sin_psi, cos_phi * sin_theta * sin_psi - sin_phi * cos_psi,
                 cos_phi * cos_theta);
}

template <typename Scalar>
Backstepping<Scalar>::HeldState::HeldState(const StateVector& x)
    : trig(AttitudeTrig<Scalar>(x)), thrust_axis(ThrustAxisFrom(trig)) {}

// PeriodMemory's values: [trig (6), thrust axis (3), force inflows (3), model inflow, which
// inflows are there (2)].
template <typename Scalar>
Backstepping<Scalar>::HeldState::HeldState(const PeriodMemory<Scalar>& memory)
    : trig(memory.values.template head<6>()),
      thrust_axis(memory.values.template segment<3>(6)),
      have_force_inflows(memory.values(13) != Scalar(0)),
      force_inflows{memory.values(9), memory.values(10), memory.values(11)},
      have_model_inflow(memory.values(14) != Scalar(0)),
      model_inflow(memory.values(12)) {}

template <typename Scalar>
void Backstepping<Scalar>::HeldState::Store(PeriodMemory<Scalar>* memory) const {
  static_assert(PeriodMemory<Scalar>::kCapacity >= 15, "a HeldState fits a PeriodMemory");
  memory->values.template head<6>() = trig;
  memory->values.template segment<3>(6) = thrust_axis;
  memory->values.template segment<3>(9) << force_inflows[0], force_inflows[1], force_inflows[2];
  memory->values(12) = model_inflow;
  memory->values(13) = Scalar(have_force_inflows ? 1 : 0);
  memory->values(14) = Scalar(have_model_inflow ? 1 : 0);
  memory->filled = true;
}

template <typename Scalar>
typename Backstepping<Scalar>::Vector3 Backstepping<Scalar>::DisturbanceEstimateRate(const StateVector& x,
                                                                                     const Internal& z,
                                                                                     const Vector3& axis) const {
  using std::max;
  // w^2 D^-1 (v - v_hat): with D = I for the model source, else D = [e_north, e_east, -axis]
  // (its inverse from the last row; R33 guarded as in the laws).
  const Scalar w(settings_.disturbance_observer_bandwidth_rad_s);
  const Vector3 innovation = x.template segment<3>(st::kVNorth) - z.template segment<3>(layout_.observed_velocity());
  if (settings_.derivatives == DerivativeSource::kModel) return w * w * innovation;
  const Scalar along = -innovation(2) / max(axis(2), Scalar(k_(kp::kMinThrustDirectionCosine)));
  return w * w * Vector3(innovation(0) + along * axis(0), innovation(1) + along * axis(1), along);
}

template <typename Scalar>
typename Backstepping<Scalar>::Vector3 Backstepping<Scalar>::DesignModelAcceleration(const StateVector& x,
                                                                                     const Internal& z,
                                                                                     const InputVector& applied,
                                                                                     const Vector3& axis) const {
  // g e3 - (T / m_hat) R e3 + heave bias / m_hat (down positive, as the heave law has it),
  // with T the design model's thrust at the collective acting: the heave law's demand
  // while the collective is free, less when it is at its stop.
  const Adaptive adapt = AdaptiveVector(z);
  const Scalar mass = adapt(bs::adaptive::kMassEstimate);
  const Scalar vertical_wind = force_balance() ? z(layout_.vertical_wind_estimate()) : Scalar(0);
  // Body velocity: only its vertical part and its horizontal magnitude enter the thrust.
  const Vector3 air_velocity = x.template segment<3>(st::kVNorth) - Vector3(Scalar(0), Scalar(0), vertical_wind);
  const Scalar w_body = axis.dot(air_velocity);
  using std::max;
  using std::sqrt;
  const Scalar horizontal = sqrt(max(air_velocity.squaredNorm() - w_body * w_body, Scalar(0)));
  const Scalar thrust = ThrustForCollective(applied(plant::input::kDeltaCol), Vector3(horizontal, Scalar(0), w_body));
  Vector3 a = -(thrust / mass) * axis;
  a(2) += k_(kp::kGravity) + adapt(bs::adaptive::kHeaveBias) / mass;
  return a;
}

template <typename Scalar>
Scalar Backstepping<Scalar>::ThrustForCollective(Scalar collective, const Vector3& body_velocity) const {
  using std::abs;
  using std::sqrt;
  // CollectiveForThrust's model forward: T = k1 (w + (2/3) Omega R theta_col - v_i) and
  // T = 2 rho A v_i sqrt(u^2 + v^2 + (w - v_i)^2 + eps^2), by Newton on v_i.
  const Scalar radius(settings_.rotor_radius);
  const Scalar c = Scalar(2) * Scalar(settings_.air_density) * Scalar(kPi) * radius * radius;
  const Scalar eps2(gen::helicopter::kAirspeedSmoothing * gen::helicopter::kAirspeedSmoothing);
  const Scalar u = body_velocity(0), v = body_velocity(1), w = body_velocity(2);
  const Scalar k1(settings_.thrust_gain_k1);
  const Scalar theta = Scalar(settings_.collective_gain) * collective + Scalar(settings_.collective_offset);
  const Scalar blade = w + Scalar(2.0 / 3.0) * Scalar(settings_.rotor_speed) * radius * theta;
  const Scalar tolerance(InflowStepTolerance_mps<Scalar>());
  Scalar vi = sqrt(abs(k1 * blade) / c);
  for (int it = 0; it < 30; ++it) {
    const Scalar s = sqrt(u * u + v * v + (w - vi) * (w - vi) + eps2);
    const Scalar residual = k1 * (blade - vi) - c * vi * s;
    const Scalar slope = -k1 - c * (s - vi * (w - vi) / s);
    if (!(slope < Scalar(0))) break;
    const Scalar step = residual / slope;
    vi -= step;
    if (abs(step) < tolerance) break;
  }
  return k1 * (blade - vi);
}

template <typename Scalar>
Scalar Backstepping<Scalar>::ModelUpwardForce(const StateVector& x, const InputVector& input, Scalar vertical_wind_mps,
                                              Status* status) const {
  ModelPoint point = DesignPoint(x);
  return ModelUpwardForce(&point, input, vertical_wind_mps, status);
}

template <typename Scalar>
Scalar Backstepping<Scalar>::ModelUpwardForce(ModelPoint* point, const InputVector& input, Scalar vertical_wind_mps,
                                              Status* status) const {
  // m (g - v_down_dot) of f: every vertical force of the model, independent of the mass.
  const Scalar mass = design_parameters_(plant::parameter::kMass);
  return mass *
         (k_(kp::kGravity) - SolvedModel(design_parameters_, point, input, vertical_wind_mps, status)(st::kVDown));
}

template <typename Scalar>
Scalar Backstepping<Scalar>::ModelUpwardForceWindSensitivity(const StateVector& x, const InputVector& input,
                                                             Scalar vertical_wind_mps, Status* status) const {
  ModelPoint point = DesignPoint(x);
  return ModelUpwardForceWindSensitivity(&point, input, vertical_wind_mps, status);
}

template <typename Scalar>
Scalar Backstepping<Scalar>::ModelUpwardForceWindSensitivity(ModelPoint* point, const InputVector& input,
                                                             Scalar vertical_wind_mps, Status* status,
                                                             Scalar* above_below) const {
  const Scalar step(kWindSensitivityStep_mps);
  const Scalar inflow = point->inflow;  // at the wind itself (ForceBalanceStepHeld's force), or the start
  if (above_below != nullptr) point->inflow = above_below[0];
  const Scalar above = ModelUpwardForce(point, input, vertical_wind_mps + step, status);
  if (above_below != nullptr) {
    above_below[0] = point->inflow;
    point->inflow = above_below[1];
  } else {
    // The inflow is nearly linear in the wind: the solve below starts from the mirror image
    // of the one above.
    point->inflow = Scalar(2) * inflow - point->inflow;
  }
  const Scalar below = ModelUpwardForce(point, input, vertical_wind_mps - step, status);
  if (above_below != nullptr) above_below[1] = point->inflow;
  return (above - below) / Scalar(2.0 * kWindSensitivityStep_mps);
}

template <typename Scalar>
typename Backstepping<Scalar>::ForceBalanceStep Backstepping<Scalar>::ForceBalanceStepAt(const StateVector& x,
                                                                                         const Internal& z,
                                                                                         const InputVector& input,
                                                                                         Status* status) const {
  return ForceBalanceStepHeld(x, nullptr, z, input, status);
}

template <typename Scalar>
typename Backstepping<Scalar>::ForceBalanceStep Backstepping<Scalar>::ForceBalanceStepHeld(
    const StateVector& x, HeldState* held, const Internal& z, const InputVector& input, Status* status) const {
  const ForceBalance estimator(settings_.force_balance);
  ForceBalanceStep step;
  step.input = input;
  const Adaptive adapt = AdaptiveVector(z);
  const Scalar wind = z(layout_.vertical_wind_estimate());
  // Over a period only the wind estimate moves (little): each solve starts from its solution
  // at the period's last stage (at the first, the sensitivity's from the force's).
  const bool warm = held != nullptr && held->have_force_inflows;
  ModelPoint point =
      held != nullptr
          ? ModelPoint(x, held->trig, warm ? held->force_inflows[0] : HoverInducedVelocity(design_parameters_))
          : DesignPoint(x);
  const Scalar force = ModelUpwardForce(&point, input, wind, status);
  Scalar* above_below = nullptr;
  if (held != nullptr) {
    if (!warm) held->force_inflows[1] = held->force_inflows[2] = point.inflow;
    held->force_inflows[0] = point.inflow;
    held->have_force_inflows = true;
    above_below = &held->force_inflows[1];
  }
  const Scalar sensitivity = ModelUpwardForceWindSensitivity(&point, input, wind, status, above_below);
  step.rates =
      estimator.Derivative(z.template segment<ForceBalance::kNumStates>(layout_.mass_estimator().offset), x(st::kVDown),
                           force, sensitivity, adapt(bs::adaptive::kMassEstimate), &step.state_dot);
  return step;
}

template <typename Scalar>
void Backstepping<Scalar>::ApplyForceBalance(const ForceBalanceStep& step, const Internal& z, Internal* z_dot) const {
  z_dot->template segment<ForceBalance::kNumStates>(layout_.mass_estimator().offset) = step.state_dot;
  const int adaptive_states = layout_.adaptive().size;
  Internal adaptation = z_dot->head(adaptive_states);
  adaptation(layout_.mass_estimate()) = step.rates.mass_kg_per_s;
  Project(z, &adaptation);  // the mass bounds hold for this estimator too
  z_dot->head(adaptive_states) = adaptation;
}

template <typename Scalar>
void Backstepping<Scalar>::StopWindup(const InputVector& applied, Internal* rates) const {
  using std::abs;
  // Anti-windup: an adaptive state does not grow while the inputs it acts through are
  // saturated (growth there only raises a gain that the actuators cannot follow).
  namespace in = plant::input;
  const Scalar limit = input_limit_ * Scalar(1.0 - 1e-9);
  const bool cyclic = abs(applied(in::kDeltaLat)) >= limit || abs(applied(in::kDeltaLon)) >= limit;
  const bool collective = abs(applied(in::kDeltaCol)) >= limit;
  const bool pedal = abs(applied(in::kDeltaPed)) >= limit;
  const bool frozen[bs::kNumNetworks] = {cyclic, cyclic, collective, pedal};
  if (collective) {
    const int mass = layout_.mass_estimate();
    (*rates)(mass) = std::min((*rates)(mass), Scalar(0));
    (*rates)(layout_.heave_bias()) = Scalar(0);
  }
  for (int i = 0; i < bs::kNumNetworks; ++i) {
    if (!frozen[i]) continue;
    if (settings_.networks == NetworkKind::kLeastParameter) {
      const int gamma = layout_.gamma_hat(i);
      (*rates)(gamma) = std::min((*rates)(gamma), Scalar(0));
    } else {
      const StateBlock weights = layout_.weights(i);
      rates->segment(weights.offset, weights.size).setZero();
    }
  }
}

template class Backstepping<double>;
template class Backstepping<float>;

}  // namespace flight
}  // namespace heli
