// The backstepping controller's reports, apart from its laws (backstepping_controller.cc):
// the log columns (AddLogColumns) and the virtual-control derivatives of every source side
// by side (Derivatives; the log's *_dot_filter / _analytic / _model / _exact columns, which
// `heli derivatives` studies).  They read the laws' evaluation and the internal states;
// nothing here acts on the helicopter.
#include <cmath>
#include <limits>
#include <string>

#include "generated/backstepping/design_model_derivatives.h"
#include "runtime/control/backstepping_controller.h"

namespace heli {
namespace {

double Nan() { return std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

BacksteppingController::DerivativeReport BacksteppingController::Derivatives(const ControllerSnapshot& s) const {
  return DerivativesFor(s, Evaluate(s.state, s.internal, s.reference));
}

BacksteppingController::DerivativeReport BacksteppingController::DerivativesFor(const ControllerSnapshot& s,
                                                                                const Evaluation& e) const {
  const Laws& laws = laws_;
  const BacksteppingStateLayout& layout = laws.layout();
  flight::Status status = flight::Status::kOk;
  InternalVector z_dot;
  laws.InternalRates(e, s.state, s.internal, s.applied_input, &z_dot, &status);
  ThrowIfFailed(status, name());
  DerivativeReport d;
  d.value << e.alpha_v, e.alpha_r, e.alpha_psi;
  d.filter << laws.FilteredVector(s.internal);
  if (settings().networks != NetworkKind::kLeastParameter) {
    // The generated analytic derivatives and Jacobians are those of the least-parameter laws.
    d.analytic.setConstant(Nan());
    d.model.setConstant(Nan());
    d.exact.setConstant(Nan());
    return d;
  }
  // The reference the laws saw (with disturbance compensation, less the observer's estimate).
  const Laws::ReferenceSample reference = laws.LawReference(s.state, s.internal, s.reference);
  const Laws::Measured m = Laws::MeasuredVector(s.state, reference);
  const Laws::ReferenceVector ref = Laws::ReferenceArguments(reference);
  const Laws::Adaptive adapt = laws.AdaptiveVector(s.internal);
  const ControllerParameterVector& k = settings().parameters;
  const Laws::Adaptive adaptation_rate = z_dot.head<Laws::kNumAdaptive>();

  // Analytic, along the design model, with the rate derivatives the control asks for.
  const Laws::Filtered filtered = laws.FilteredVector(s.internal);
  // d/dt of the filter's alpha_V_dot estimate.
  const Eigen::Vector2d signal_dot(z_dot(layout.filter_derivative(bs::filtered::kAlphaVDotFilteredNorth)),
                                   z_dot(layout.filter_derivative(bs::filtered::kAlphaVDotFilteredEast)));
  Eigen::Vector2d alpha_v_dot, alpha_v_ddot, alpha_r_dot;
  double alpha_psi_dot = 0.0;
  bs::DesignModelDerivatives<double>(m, ref, adapt, filtered, Eigen::Vector2d::Zero(), e.omega_dot, k, &alpha_v_dot,
                                     &alpha_v_ddot, nullptr, &alpha_psi_dot);
  // alpha_R is built on the alpha_V_dot the laws used: the filter's estimate (whose
  // derivative is the filter's), or the analytic or the model's alpha_V_dot (whose
  // derivative is taken through the design model).
  const bool analytic = settings().derivatives == DerivativeSource::kAnalytic;
  const bool model = settings().derivatives == DerivativeSource::kModel;
  Laws::Filtered used = filtered;
  const Eigen::Vector2d* used_signal_dot = &signal_dot;
  if (analytic || model) {
    used.head<2>() = analytic ? alpha_v_dot : Eigen::Vector2d(e.model_derivatives.head<2>());
    used_signal_dot = nullptr;
  }
  bs::DesignModelDerivatives<double>(m, ref, adapt, used, analytic || model ? alpha_v_ddot : signal_dot, e.omega_dot, k,
                                     nullptr, nullptr, &alpha_r_dot, nullptr);
  d.analytic << alpha_v_dot, alpha_r_dot, alpha_psi_dot;

  // Model and exact: generated Jacobians times the derivatives of their arguments along
  // the full model (with the input the controller commanded) and along the true
  // trajectory; with the model source, alpha_R's alpha_V_dot signal differentiated along
  // the true trajectory too.
  const Eigen::Vector2d true_alpha_v_ddot =
      model ? laws.ModelAlphaVDdot(s.state, s.state_derivative, reference, laws.BeliefFrom(s.internal), filtered,
                                   s.applied_input, adaptation_rate, &status)
            : Eigen::Vector2d::Zero();
  if (model) used_signal_dot = &true_alpha_v_ddot;

  d.model = model ? e.model_derivatives
                  : laws.AlongArguments(
                        m, ref, adapt, used,
                        Laws::ArgumentRates(
                            laws.ModelStateDerivative(s.state, laws.BeliefFrom(s.internal), s.applied_input, &status),
                            reference, adaptation_rate),
                        used_signal_dot);
  d.exact = laws.AlongArguments(m, ref, adapt, used,
                                Laws::ArgumentRates(s.state_derivative, reference, adaptation_rate), used_signal_dot);
  ThrowIfFailed(status, name());
  return d;
}

void BacksteppingController::AddLogColumns(const ControllerSnapshot& s, LogRow* row) const {
  // Naming: no evaluation (the default snapshot has no internal states); values are 0.
  const bool naming = row->naming();
  const Evaluation e = naming ? Evaluation{} : Evaluate(s.state, s.internal, s.reference);
  const DerivativeReport d = naming ? DerivativeReport{} : DerivativesFor(s, e);
  const Laws& laws = laws_;
  const BacksteppingStateLayout& layout = laws.layout();
  auto internal = [&](int i) { return naming ? 0.0 : s.internal(i); };
  row->Add("thrust_command", "N", e.thrust);
  row->Add("thrust_demand", "N", e.thrust_demand);
  row->Add("mass_estimate", "kg", internal(layout.mass_estimate()));
  row->Add("heave_bias", "N", naming ? 0.0 : laws.AdaptiveVector(s.internal)(bs::adaptive::kHeaveBias));
  // The force-balance estimator's excitation measure and whether the mass adapts (the
  // Lyapunov law always adapts).
  flight::Status status = flight::Status::kOk;
  const ForceBalanceEstimator::Rates mass_rates =
      naming || !laws.force_balance() ? ForceBalanceEstimator::Rates{}
                                      : laws.ForceBalanceStepAt(s.state, s.internal, s.applied_input, &status).rates;
  ThrowIfFailed(status, name());
  row->Add("mass_excitation", "1", mass_rates.excitation);
  row->Add("vertical_wind_estimate", "m/s", naming ? 0.0 : laws.BeliefFrom(s.internal).vertical_wind_mps);
  row->Add("mass_adapting", "1", laws.force_balance() ? (mass_rates.adapting ? 1.0 : 0.0) : 1.0);
  if (laws.disturbance_observer()) {  // its acceleration estimate (the paper's law has none)
    // NED with the model source; else north, east and along the thrust axis (backstepping.cc).
    const bool ned = settings().derivatives == DerivativeSource::kModel;
    const char* const kAxes[3] = {"north", "east", ned ? "down" : "thrust_axis"};
    for (int i = 0; i < 3; ++i) {
      row->Add(std::string("disturbance_estimate_") + kAxes[i], "m/s^2", internal(layout.observed_disturbance() + i));
    }
  }
  const bool least = settings().networks == NetworkKind::kLeastParameter;
  for (int i = 0; i < bs::kNumNetworks; ++i) {
    double value = 0.0;
    if (least) {
      value = internal(layout.gamma_hat(i));
    } else if (!naming) {
      const StateBlock weights = layout.weights(i);
      double norm2 = 0.0;
      for (int j = 0; j < weights.size; ++j) norm2 += std::pow(s.internal(weights.offset + j), 2);
      value = std::sqrt(norm2);
    }
    row->Add((least ? "gamma_hat_" : "weight_norm_") + std::to_string(i + 1), "1", value);
  }
  for (int i = 0; i < bs::kNumNetworks; ++i) {
    row->Add("network_activation_norm_" + std::to_string(i + 1), "1", e.network_norms(i));
  }
  for (int i = 0; i < bs::error::kSize; ++i) row->Add(bs::error::kInfo[i].name, bs::error::kInfo[i].unit, e.errors(i));
  for (int i = 0; i < bs::virtual_control::kSize; ++i) {
    const std::string v = bs::virtual_control::kInfo[i].name;
    const char* rate_unit = bs::virtual_control_rate::kInfo[i].unit;
    row->Add(v, bs::virtual_control::kInfo[i].unit, d.value(i));
    row->Add(v + "_dot_filter", rate_unit, d.filter(i));
    row->Add(v + "_dot_analytic", rate_unit, d.analytic(i));
    row->Add(v + "_dot_model", rate_unit, d.model(i));
    row->Add(v + "_dot_exact", rate_unit, d.exact(i));
  }
  row->Add("rate_solve_determinant", "1", e.rate_solve_determinant);
}

}  // namespace heli
