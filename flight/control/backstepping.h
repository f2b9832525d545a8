// The adaptive backstepping controller of Zhou et al. 2017 (controller-reconstruction.md
// sections 2-4), on the laws generated from derivation/models/backstepping.py.
//
// Per sample: heave law -> T_int (floored, for the other laws) and the raw heave demand ->
// collective (inverting the design model's blade-element and momentum thrust); position, velocity, thrust-direction and
// body-rate steps -> cyclic; heading -> pedal.  Internal states: the mass estimate and the
// four network parameters (least-parameter networks) or every weight (full-weight networks), and three second-order
// command filters on alpha_V, alpha_R, alpha_psi.
//
// Virtual-control derivatives come from `derivatives`:
//   filter    the command filters' derivative estimates (the paper's choice);
//   model     the generated Jacobians of the virtual controls times the derivatives of their
//             arguments along the full generated plant model f(x_hat, u, p_design): the
//             mass estimate for the mass, the heave-bias estimate as a vertical force, no wind
//             (the controller does not know it) but a disturbance observer on the velocity
//             for what f misses; u the input acting (between samples the held one; at a
//             sample the output being computed, by two passes from the filter source's);
//             alpha_R's alpha_V_ddot the central difference of the model's alpha_V_dot along
//             the model's trajectory.  Drag, rotor tilt and the flapping dynamics, which the
//             design model leaves out, are in f; the collective is inverted on f too (the
//             heave law's upward force from every force of f), so that the mass estimate
//             carries no thrust-model error;
//   analytic  the generated chain-rule derivatives through the design model: alpha_V_dot
//             directly, alpha_R_dot and alpha_psi_dot as a0 + G omega_dot with the 3x3
//             system (I - G) omega_dot = a0 + feedback solved each sample.  When the
//             cyclic or the pedal saturates, its rate derivatives are not achievable:
//             they are replaced by those the saturated inputs give in the design model and
//             the other rows are solved again, so that the derivatives (alpha_psi_dot
//             holds -tan(phi) q_dot) follow what the helicopter can do.
// Disturbance compensation (settings.disturbance_compensation, off in the paper's law): the
// velocity disturbance observer's horizontal estimate fed forward into the velocity law
// through the reference acceleration the laws see (LawReference), for every source.
// The filters run in both modes, so the log always holds both estimates and the exact
// derivative along the trajectory (generated Jacobians times the true state derivative).
//
// Guards (docs/backstepping.md): R33 and cos^2(theta) bounded below and the thrust bounded
// below by a fraction of m_hat g, as smooth parts of the generated laws; the mass
// estimate and the network parameters kept in known bounds by projection (the laws use
// the bounded values, the adaptation stops at the bounds); a near-singular (I - G) falls back to
// G = 0 for that evaluation (its determinant is logged).  Adaptation stops growing while
// the inputs it acts through are saturated (anti-windup): cyclic for networks 1 and 2,
// collective for network 3 and the mass estimate, pedal for network 4; and the mass
// estimate and network 3 stop while the thrust is held at its floor.
//
// Flight library: templated on Scalar (double, float), fixed-size, no allocation, no
// exceptions.  The settings are plain double structs filled on the ground
// (runtime/scenario/backstepping_gains.h) and converted to Scalar once; settings that make a
// law singular give kInvalidConfiguration (SettingsProblem says which).  The ground side's
// class (runtime/control/backstepping_controller.h) adds the log columns and the
// derivative reports.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "flight/control/backstepping_state_layout.h"
#include "flight/control/command_filter.h"
#include "flight/control/controller.h"
#include "flight/control/controller_types.h"
#include "flight/control/mass_estimator.h"
#include "flight/inflow.h"
#include "generated/backstepping/model_info.h"

namespace heli {
namespace flight {

using ControllerParameters = Eigen::Matrix<double, bs::parameter::kSize, 1>;

// Model source at a sample: at most this many passes of (input -> derivatives along f ->
// laws -> input) (BacksteppingSettings::model_source_passes, docs/backstepping.md).
inline constexpr int kMaxModelSourcePasses = 10;

struct BacksteppingSettings {
  NetworkKind networks = NetworkKind::kLeastParameter;
  DerivativeSource derivatives = DerivativeSource::kFilter;
  ControllerParameters parameters = ControllerParameters::Zero();  // gains + design model
  double initial_mass_estimate_kg = 0.5;
  // Projection onto a known compact set: the laws use m_hat in [min, max] and each
  // Gamma_hat_i in [0, max_gamma_hat_i], and the adaptation stops at the bounds.
  double min_mass_estimate_kg = 0.2;
  double max_mass_estimate_kg = 30.0;
  Eigen::Vector4d initial_gamma_hat = Eigen::Vector4d::Zero();
  Eigen::Vector4d max_gamma_hat = Eigen::Vector4d::Constant(1e6);
  // Full-weight networks: W_dot = rate (H e^T - leakage W).
  Eigen::Vector4d weight_rate = Eigen::Vector4d::Zero();
  Eigen::Vector4d weight_leakage = Eigen::Vector4d::Zero();
  CommandFilterOptions filter_v, filter_r, filter_psi;
  // The loop's input saturation: adaptation is frozen against saturated inputs.
  double input_limit = 1.0;
  // Plant quantities for the collective inversion (design model).
  double air_density = 1.225, rotor_radius = 0.8, rotor_speed = 167.0, thrust_gain_k1 = 0.0;
  double collective_gain = 0.2, collective_offset = 0.0;
  // The full plant model the `model` derivative source differentiates along: what the
  // controller believes the helicopter is (the design parameter set).
  Parameters<double> design_parameters = Parameters<double>::Zero();
  // Bandwidth of the disturbance observer on the velocity [rad/s]: with the model source,
  // what f misses (wind first) enters the derivatives through it.
  double disturbance_observer_bandwidth_rad_s = 2.0;
  // Disturbance compensation (not the paper's law; off by default, which is the paper's):
  // the observer runs for every derivative source (the filter and analytic sources predict
  // the velocity with the design model's translational dynamics, g e3 - (T/m_hat) R e3)
  // and its horizontal estimate d_hat enters the velocity law as feedforward, through the
  // reference acceleration the laws see: a_ref - d_hat (and the jerk - d_hat_dot), so that
  // alpha_V carries + m_hat d_hat / T and the Lyapunov mass law's regressor alpha_P_dot
  // becomes the acceleration really demanded (LawReference, docs/backstepping.md).  The
  // vertical axis keeps the heave-bias estimate.
  bool disturbance_compensation = false;
  // The largest horizontal disturbance acceleration fed forward [m/s^2] (the estimate's
  // direction kept).
  double disturbance_compensation_limit_mps2 = 5.0;
  // Model source at a sample: passes of (input -> derivatives along f -> laws -> input),
  // from the filter source's input.  The derivatives depend on the input (through the
  // flapping and the thrust), the input on the derivatives: more passes come closer to the
  // fixed point (simulation 1, alpha_R_q relative rms error 0.43 with 2, 0.27 with 3, within
  // 3 % of that with 4 or 6) but feed the sensor noise of the realistic loop through the
  // flapping's fast feedthrough (simulation_2_realistic: 4.6 / 8 cyclic reversals per
  // second with 2, 8.4 / 12 with 3).  docs/backstepping.md.
  int model_source_passes = 2;
  // The mass estimate: the paper's Lyapunov law, or the force-balance least squares that
  // keeps a heave disturbance (the heave-bias state) apart and adapts the mass only under
  // vertical excitation (flight/control/mass_estimator.h).
  MassEstimator mass_estimator = MassEstimator::kLyapunov;
  ForceBalanceOptions force_balance;
};

// Why these settings make a law singular, or null if they do not (the ground side throws
// it as an InputError, prefixed "backstepping: ").
const char* BacksteppingSettingsProblem(const BacksteppingSettings& settings);

template <typename ScalarType>
class Backstepping final : public ControllerLaws<ScalarType> {
 public:
  using Scalar = ScalarType;
  using StateVector = State<Scalar>;
  using InputVector = Input<Scalar>;
  using Internal = InternalState<Scalar>;
  using ReferenceSample = Reference<Scalar>;
  using Vector2 = flight::Vector2<Scalar>;
  using Vector3 = flight::Vector3<Scalar>;
  using Vector4 = flight::Vector4<Scalar>;
  using Matrix3 = flight::Matrix3<Scalar>;
  using Measured = Eigen::Matrix<Scalar, bs::measured::kSize, 1>;
  using ReferenceVector = Eigen::Matrix<Scalar, bs::reference::kSize, 1>;
  // The least-parameter laws' adaptive arguments (bs::adaptive; the internal states are
  // laid out by layout()).
  static constexpr int kNumAdaptive = bs::adaptive::kSize;
  using Adaptive = Eigen::Matrix<Scalar, kNumAdaptive, 1>;
  using Filtered = Eigen::Matrix<Scalar, bs::filtered::kSize, 1>;
  // The arguments of the generated virtual-control Jacobians, [m, ref, adapt].
  static constexpr int kNumArguments = bs::measured::kSize + bs::reference::kSize + kNumAdaptive;
  using ArgumentVector = Eigen::Matrix<Scalar, kNumArguments, 1>;
  using ForceBalance = ForceBalanceEstimator<Scalar>;

  // kInvalidConfiguration in status() (and from every call) when BacksteppingSettingsProblem
  // finds a problem.
  explicit Backstepping(const BacksteppingSettings& settings);

  const char* name() const override;
  Status status() const { return status_; }
  int num_internal_states() const override { return layout_.size(); }
  Status InitialInternalState(const StateVector& x0, const ReferenceSample& r0, Internal* z) const override;
  Status Output(const StateVector& x, const Internal& z, const ReferenceSample& r, InputVector* u) const override;
  Status InternalDerivative(const StateVector& x, const Internal& z, const ReferenceSample& r,
                            const InputVector& applied, Internal* z_dot) const override;
  Status OutputAndDerivative(const StateVector& x, const Internal& z, const ReferenceSample& r, Scalar input_limit,
                             InputVector* u, Internal* z_dot) const override;
  // InternalDerivative with what the period's stages share kept in `memory` (HeldState).
  Status InternalDerivativeInPeriod(const StateVector& x, const Internal& z, const ReferenceSample& r,
                                    const InputVector& applied, PeriodMemory<Scalar>* memory,
                                    Internal* z_dot) const override;

  const BacksteppingSettings& settings() const { return settings_; }
  // Where each internal state sits (backstepping_state_layout.h).
  const BacksteppingStateLayout& layout() const { return layout_; }
  bool force_balance() const { return settings_.mass_estimator == MassEstimator::kForceBalance; }

  // One evaluation of the force-balance mass estimator: the input it was taken with, its
  // rates and the derivatives of its states.
  struct ForceBalanceStep {
    InputVector input = InputVector::Zero();
    typename ForceBalance::Rates rates;
    typename ForceBalance::State state_dot = ForceBalance::State::Zero();
  };

  // One evaluation of the laws.
  struct Evaluation {
    Scalar thrust = Scalar(0);         // T_int used by the laws (guarded)
    Scalar thrust_demand = Scalar(0);  // raw heave demand, for the collective
    Vector2 alpha_v = Vector2::Zero(), alpha_r = Vector2::Zero();
    Scalar alpha_psi = Scalar(0);
    Vector3 omega_dot = Vector3::Zero();    // rate derivatives the control produces
    Vector3 lat_lon_ped = Vector3::Zero();  // delta_lat, delta_lon, delta_ped (unsaturated)
    Eigen::Matrix<Scalar, bs::error::kSize, 1> errors = Eigen::Matrix<Scalar, bs::error::kSize, 1>::Zero();
    Vector4 network_norms = Vector4::Zero();  // ||H_i||^2
    Internal adaptation;                      // d/dt of the adaptive states
    // Analytic source only.
    Vector2 alpha_v_dot = Vector2::Zero();
    // Model source only: the derivatives the laws used, [alpha_V_dot, alpha_R_dot, alpha_psi_dot].
    Filtered model_derivatives = Filtered::Zero();
    StateVector model_state_derivative = StateVector::Zero();  // f along which they were taken
    // Model source with the force-balance estimator: its step at the input the last pass
    // acted with (InternalRates takes it instead of evaluating the same forces again).
    std::optional<ForceBalanceStep> force_balance;
    Vector3 measured_velocity = Vector3::Zero();
    Scalar rate_solve_determinant = Scalar(1);
    // kInflowNotConverged when a model evaluation's inflow failed (model source).
    Status status = Status::kOk;
  };
  // `acting`: the input acting on the helicopter, for the model source (null: at a sample,
  // the output the filter source gives).
  Evaluation Evaluate(const StateVector& x, const Internal& z, const ReferenceSample& r,
                      const InputVector* acting = nullptr) const;

  // Collective that gives `thrust` in the design model at body velocity (u, v, w) [m/s].
  Scalar CollectiveForThrust(Scalar thrust, const Vector3& body_velocity) const;

  // What the model source's f holds beyond the design set: the adaptive estimates (mass,
  // heave bias) and the disturbance observer's acceleration estimate [m/s^2, NED].
  struct ModelBelief {
    Adaptive adapt;
    Vector3 disturbance_mps2;
    Scalar vertical_wind_mps;  // force-balance mass estimator's wind estimate, down positive
  };

  // The reference the laws see at (x, z): r itself, or with disturbance compensation the
  // horizontal acceleration less the observer's estimate (and the jerk less its rate).
  ReferenceSample LawReference(const StateVector& x, const Internal& z, const ReferenceSample& r) const;
  bool disturbance_observer() const { return layout_.disturbance_observer().present(); }

  // --- parts of the laws, public for the ground side's reports and the tests ---------
  // (runtime/control/backstepping_reports.cc).  Functions that evaluate the full model
  // record an inflow failure in *status (never reset it to kOk).

  // d/dt of the internal states from an evaluation of the laws at (x, z): the adaptive
  // laws with projection and anti-windup, and the command filters.
  void InternalRates(const Evaluation& e, const StateVector& x, const Internal& z, const InputVector& applied,
                     Internal* z_dot, Status* status) const;
  static Measured MeasuredVector(const StateVector& x, const ReferenceSample& r);
  static ReferenceVector ReferenceArguments(const ReferenceSample& r);
  Adaptive AdaptiveVector(const Internal& z) const;
  Filtered FilteredVector(const Internal& z) const;
  ModelBelief BeliefFrom(const Internal& z) const;
  // d/dt of [m, ref, adapt] from the state derivative, the reference and the adaptation rates.
  static ArgumentVector ArgumentRates(const StateVector& x_dot, const ReferenceSample& r,
                                      const Adaptive& adaptation_rate);
  // Generated Jacobians times `rates`: [alpha_V_dot, alpha_R_dot, alpha_psi_dot].  alpha_R is
  // built on the alpha_V_dot held in `filtered`, whose derivative is `used_alpha_v_ddot`
  // (null: the design model's alpha_V_dot along `rates`).  `alpha_v_dot` (optional): alpha_V's
  // Jacobian times `rates`, when the caller has it (AlphaVDotAlong at the same arguments).
  Filtered AlongArguments(const Measured& m, const ReferenceVector& ref, const Adaptive& adapt,
                          const Filtered& filtered, const ArgumentVector& rates, const Vector2* used_alpha_v_ddot,
                          const Vector2* alpha_v_dot = nullptr) const;
  // The full model the model source differentiates along: f(x, u, p_design) with the
  // belief, no wind; its inflow solved from `inflow_start` (null: the hover value) into
  // `inflow` (optional); `trig` (optional) x's AttitudeTrig.
  StateVector ModelStateDerivative(const StateVector& x, const ModelBelief& belief, const InputVector& input,
                                   Status* status, const Scalar* inflow_start = nullptr, Scalar* inflow = nullptr,
                                   const Eigen::Matrix<Scalar, 6, 1>* trig = nullptr) const;
  // (the adaptation rates re-evaluated along it by the filter laws on `filtered`).
  // `inflow_at_x` (optional): the inflow at x, where the solves at the neighbouring states
  // start (null: the hover value).
  Vector2 ModelAlphaVDdot(const StateVector& x, const StateVector& x_dot, const ReferenceSample& r,
                          const ModelBelief& belief, const Filtered& filtered, const InputVector& input,
                          const Adaptive& adaptation_rate, Status* status, const Scalar* inflow_at_x = nullptr) const;
  // The design model's translational acceleration at x with the collective of `applied`
  // acting (NED) [m/s^2], given the thrust axis R e3: what the disturbance observer
  // predicts for the filter and analytic sources.
  Vector3 DesignModelAcceleration(const StateVector& x, const Internal& z, const InputVector& applied,
                                  const Vector3& thrust_axis) const;
  // R e3 at x: the thrust axis (NED, the rotor's thrust acts along -R e3).
  static Vector3 ThrustAxis(const StateVector& x);
  // The disturbance estimate's rate at (x, z) (the observer's, InternalRates).
  Vector3 DisturbanceEstimateRate(const StateVector& x, const Internal& z, const Vector3& thrust_axis) const;
  // The design model's thrust at `collective` and body velocity (u, v, w) [N]: the inverse
  // of CollectiveForThrust.
  Scalar ThrustForCollective(Scalar collective, const Vector3& body_velocity) const;
  // The force-balance estimator's step at (x, z) with `input` acting.
  ForceBalanceStep ForceBalanceStepAt(const StateVector& x, const Internal& z, const InputVector& input,
                                      Status* status) const;

 private:
  // The full model at one state x, evaluated there several times (the collective's secant
  // iterations, a force and its wind sensitivity's differences): the attitude's
  // trigonometry computed once, and each inflow solve started from the last one's solution
  // there (the first from the hover value of the design set).
  struct ModelPoint {
    ModelPoint(const StateVector& state, Scalar initial_inflow)
        : x(state), trig(AttitudeTrig<Scalar>(state)), inflow(initial_inflow) {}
    ModelPoint(const StateVector& state, const Eigen::Matrix<Scalar, 6, 1>& state_trig, Scalar initial_inflow)
        : x(state), trig(state_trig), inflow(initial_inflow) {}
    const StateVector& x;
    Eigen::Matrix<Scalar, 6, 1> trig;
    Scalar inflow;  // the next solve's start [m/s]
  };
  ModelPoint DesignPoint(const StateVector& x) const { return ModelPoint(x, HoverInducedVelocity(design_parameters_)); }
  // What every evaluation at a state x shares, computed once per x: the attitude's
  // trigonometry (AttitudeTrig) and the thrust axis R e3 from it; and, as the next
  // evaluation's starts, the last inflow solutions of the full model there (the force-balance
  // estimator's force and its wind sensitivity's solves above and below, the model source's
  // f).  Over a control period x and the input are held, only z moves: the period's stages
  // keep one in their PeriodMemory.
  struct HeldState {
    explicit HeldState(const StateVector& x);
    explicit HeldState(const PeriodMemory<Scalar>& memory);
    void Store(PeriodMemory<Scalar>* memory) const;
    Eigen::Matrix<Scalar, 6, 1> trig;
    Vector3 thrust_axis;
    bool have_force_inflows = false;
    Scalar force_inflows[3] = {};  // [at the wind estimate, above, below] [m/s]
    bool have_model_inflow = false;
    Scalar model_inflow = Scalar(0);  // [m/s]
  };
  static Vector3 ThrustAxisFrom(const Eigen::Matrix<Scalar, 6, 1>& trig);
  // Evaluate, LawReference, InternalRates and ForceBalanceStepAt at x with `held` its HeldState
  // (null: computed where needed).  `rates_only`: only what InternalRates reads (the
  // virtual controls, the adaptation rates, the model source's f and force-balance step).
  Evaluation EvaluateHeld(const StateVector& x, HeldState* held, const Internal& z, const ReferenceSample& r,
                          const InputVector* acting, bool rates_only = false) const;
  ReferenceSample LawReferenceHeld(const StateVector& x, HeldState* held, const Internal& z,
                                   const ReferenceSample& r) const;
  void InternalRatesHeld(const Evaluation& e, const StateVector& x, HeldState* held, const Internal& z,
                         const InputVector& applied, Internal* z_dot, Status* status) const;
  ForceBalanceStep ForceBalanceStepHeld(const StateVector& x, HeldState* held, const Internal& z,
                                        const InputVector& input, Status* status) const;
  // Force-balance mass estimator: the full model's upward force at x with `input` in a
  // vertical wind [N], and its wind sensitivity dF/dw [N s/m].
  Scalar ModelUpwardForce(const StateVector& x, const InputVector& input, Scalar vertical_wind_mps,
                          Status* status) const;
  Scalar ModelUpwardForce(ModelPoint* point, const InputVector& input, Scalar vertical_wind_mps, Status* status) const;
  Scalar ModelUpwardForceWindSensitivity(const StateVector& x, const InputVector& input, Scalar vertical_wind_mps,
                                         Status* status) const;
  // `above_below` (optional): the starts of the solves above and below the wind, which
  // receive their solutions (null: the point's, and its mirror image below).
  Scalar ModelUpwardForceWindSensitivity(ModelPoint* point, const InputVector& input, Scalar vertical_wind_mps,
                                         Status* status, Scalar* above_below = nullptr) const;
  // f(x, u, p) at the point, its inflow solved from the point's last solution.
  StateVector SolvedModel(const Parameters<Scalar>& p, ModelPoint* point, const InputVector& u,
                          Scalar vertical_wind_mps, Status* status) const;
  // A step's rates into z_dot: its states', and the mass estimate's (projected).
  void ApplyForceBalance(const ForceBalanceStep& step, const Internal& z, Internal* z_dot) const;
  // The adaptation's projection onto the bounds, and its anti-windup against `applied`.
  void Project(const Internal& z, Internal* adaptation) const;
  void StopWindup(const InputVector& applied, Internal* adaptation) const;
  // The measured entries of a state vector (or of its derivative), with the given yaw error
  // (or its rate).
  static Measured PickMeasured(const StateVector& v, Scalar yaw_error);
  // alpha_V_dot along the full model, and its derivative along the direction (x_dot, the
  // reference's own derivatives, adaptation_rate) with `input` held.
  Vector2 ModelAlphaVDot(const StateVector& x, const ReferenceSample& r, const ModelBelief& belief,
                         const InputVector& input, const Adaptive& adaptation_rate, Status* status,
                         const Scalar* inflow_start) const;
  // alpha_V_dot along `rates` (generated Jacobians times them).
  Vector2 AlphaVDotAlong(const Measured& m, const ReferenceVector& ref, const Adaptive& adapt,
                         const ArgumentVector& rates) const;
  // The model source's derivatives at x with `input` acting, alpha_R built on the model's
  // alpha_V_dot; `model_state_derivative` (optional) receives f.
  Filtered ModelDerivatives(const StateVector& x, const ReferenceSample& r, const ModelBelief& belief,
                            const Filtered& filtered, const InputVector& input, const Adaptive& adaptation_rate,
                            StateVector* model_state_derivative, Status* status, HeldState* held = nullptr) const;
  // The helicopter's inputs for an evaluation at x, before saturation.
  InputVector InputsFor(const Evaluation& e, const StateVector& x, const ModelBelief& belief, Status* status) const;
  // Model source: the collective for which the full model's upward force at x is
  // `upward_force` [N], the other inputs `u` (its collective the first guess).
  Scalar ModelCollective(Scalar upward_force, const StateVector& x, const ModelBelief& belief, InputVector u,
                         Status* status) const;
  InputVector SaturatedInput(const InputVector& u) const { return u.cwiseMax(-input_limit_).cwiseMin(input_limit_); }

  // The parts of Evaluate: the least-parameter laws (filter or analytic derivatives), the
  // analytic variant's solve for the rate derivatives (with saturated channels), and the
  // full-weight networks.
  // `laws`: the filter laws (on `filtered`) or the analytic laws.  `rates_only` (filter laws):
  // the virtual controls and the adaptation rates, not the rate derivatives, the inputs
  // for them, the errors or the network norms.
  void EvaluateLeastParameter(const Measured& m, const ReferenceVector& ref, const Adaptive& adapt,
                              const Filtered& filtered, DerivativeSource laws, Evaluation* e,
                              bool rates_only = false) const;
  void ResolveAnalyticRates(const Measured& m, const Vector3& offset, const Matrix3& gain, const Vector3& feedback,
                            Evaluation* e) const;
  void EvaluateFullWeights(const Measured& m, const ReferenceVector& ref, const Adaptive& adapt,
                           const Filtered& filtered, const Internal& z, Evaluation* e) const;

  BacksteppingSettings settings_;
  BacksteppingStateLayout layout_;  // from settings_, once
  Status status_ = Status::kOk;
  // settings_ in Scalar.
  Eigen::Matrix<Scalar, bs::parameter::kSize, 1> k_;
  Parameters<Scalar> design_parameters_;
  Scalar min_mass_, max_mass_, input_limit_;
  Vector4 max_gamma_hat_, weight_rate_, weight_leakage_;
  CommandFilter<Scalar> filter_v_, filter_r_, filter_psi_;
  InflowSolverOptions inflow_options_;
};

extern template class Backstepping<double>;
extern template class Backstepping<float>;

}  // namespace flight
}  // namespace heli
