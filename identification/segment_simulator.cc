#include "identification/segment_simulator.h"

#include <algorithm>
#include <cmath>

#include "runtime/text.h"
#include "runtime/rk4.h"

namespace heli {
namespace ident {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using JetVector = Eigen::Matrix<Jet, Eigen::Dynamic, 1>;

// A state that grows beyond this is treated as divergence of the simulation.
constexpr double kDivergenceBound = 1e6;

// Why a segment could not be simulated: the model failed at `failed_at`, or the state
// diverged before `t` (seconds into the segment).
std::string FailureMessage(bool model_failed, double failed_at, double t) {
  return model_failed ? "the model could not be evaluated at t = " + FormatNumber(failed_at, 6) +
                            " s into the segment (for example no inflow solution)"
                      : "the simulation diverged " + FormatNumber(t, 6) + " s into the segment";
}

bool Finite(const VectorXd& x) {
  return x.allFinite() && x.cwiseAbs().maxCoeff() < kDivergenceBound;
}

// Fractional sample index of time t (seconds since the segment's first sample).
struct Clock {
  int first;
  double dt;
  double Index(double t) const { return first + t / dt; }
};

// Value of logged signal `route` at fractional index s, or of the held sample `held`.
double RouteValue(const SignalRoute& route, double s, int held, bool hold) {
  if (route.kind == SignalRoute::kConstant) return route.constant;
  if (hold) return route.signal->Sample(held);
  double value, slope;
  route.signal->Evaluate(s, &value, &slope);
  return value;
}

}  // namespace

SampledSignal::SampledSignal(const std::vector<double>& values)
    : values_(values),
      grid_(values.data(), 0, static_cast<int>(values.size())),
      interpolator_(grid_) {}

void SampledSignal::Evaluate(double s, double* value, double* slope) const {
  interpolator_.Evaluate(s, value, slope);
}

Jet SampledSignal::Evaluate(const Jet& s) const {
  Jet value;
  interpolator_.Evaluate(s, &value);
  return value;
}

bool SimulateSegment(const SimulationSetup& setup, int first, int count, const SegmentUnknowns& z,
                     bool with_sensitivities, DerivativeMethod method, SegmentTrajectory* out) {
  const IdentModel& model = *setup.model;
  const int n = model.num_states(), m = model.num_inputs(), np = model.num_parameters();
  const int ne = model.num_exogenous();
  const int ns = static_cast<int>(setup.simulated_states.size());
  const int nt = static_cast<int>(setup.free_parameters.size());
  const int nd = static_cast<int>(setup.delayed_inputs.size());
  const int nb = static_cast<int>(setup.bias_inputs.size());
  const int nz = setup.num_unknowns();
  const double h = setup.dt / setup.substeps;
  const Clock clock{first, setup.dt};

  out->ok = false;
  out->failure.clear();
  out->has_sensitivities = with_sensitivities;
  out->states.resize(ns, count + 1);
  if (with_sensitivities) out->sensitivities.setZero(static_cast<Eigen::Index>(ns) * (count + 1), nz);

  std::vector<double> parameters = setup.parameters;
  for (int l = 0; l < nt; ++l) parameters[setup.free_parameters[l]] = z.theta[l];
  std::vector<double> delay(m, 0.0), bias(m, 0.0);
  for (int l = 0; l < nd; ++l) delay[setup.delayed_inputs[l]] = z.delays[l];
  for (int l = 0; l < nb; ++l) bias[setup.bias_inputs[l]] += z.biases[l];

  int held = first;  // sample whose inputs a zero-order hold applies in the current step
  bool model_failed = false;
  double failed_at = 0.0;
  std::vector<double> exo(std::max(ne, 1), 0.0);
  auto fill_exogenous = [&](double s) {
    for (int e = 0; e < ne; ++e) exo[e] = RouteValue(setup.exogenous[e], s, held, setup.hold_inputs);
  };

  if (method == DerivativeMethod::kAnalytic || !with_sensitivities) {
    // ---- double arithmetic: values, and the variational equations when asked ----------
    VectorXd x_full(n), u(m), f(n);
    MatrixXd a(n, n), b(n, m), d(n, np);
    std::vector<double> slope(m, 0.0);
    double warm = model.InitialWarmStart(parameters.data());
    const int width = with_sensitivities ? nz : 0;

    auto derivative = [&](double t, const VectorXd& y) -> VectorXd {
      const double s = clock.Index(t);
      for (int i = 0; i < n; ++i) {
        if (setup.states[i].kind != SignalRoute::kSimulated) x_full(i) = RouteValue(setup.states[i], s, held, false);
      }
      for (int i = 0; i < ns; ++i) x_full(setup.simulated_states[i]) = y(i);
      for (int j = 0; j < m; ++j) {
        const SignalRoute& route = setup.inputs[j];
        slope[j] = 0.0;
        if (route.kind == SignalRoute::kConstant) {
          u(j) = route.constant;
        } else if (setup.hold_inputs) {
          u(j) = route.signal->Sample(held);
        } else {
          route.signal->Evaluate(s - delay[j] / setup.dt, &u(j), &slope[j]);
        }
        u(j) += bias[j];
      }
      fill_exogenous(s);
      VectorXd dy = VectorXd::Zero(y.size());
      if (!model.Evaluate(x_full.data(), u.data(), parameters.data(), exo.data(), &warm, f.data(),
                          width ? a.data() : nullptr, width ? b.data() : nullptr,
                          width ? d.data() : nullptr)) {
        if (!model_failed) failed_at = t;
        model_failed = true;
        return dy;
      }
      for (int i = 0; i < ns; ++i) dy(i) = f(setup.simulated_states[i]);
      if (width == 0) return dy;
      const Eigen::Map<const MatrixXd> S(y.data() + ns, ns, nz);
      Eigen::Map<MatrixXd> dS(dy.data() + ns, ns, nz);
      for (int i = 0; i < ns; ++i) {
        const int row = setup.simulated_states[i];
        for (int j = 0; j < ns; ++j) dS.row(i) += a(row, setup.simulated_states[j]) * S.row(j);
        for (int l = 0; l < nt; ++l) dS(i, l) += d(row, setup.free_parameters[l]);
        for (int l = 0; l < nd; ++l) {
          const int input = setup.delayed_inputs[l];
          dS(i, setup.delay_offset() + l) -= b(row, input) * slope[input] / setup.dt;
        }
        for (int l = 0; l < nb; ++l) dS(i, setup.bias_offset() + l) += b(row, setup.bias_inputs[l]);
      }
      return dy;
    };

    VectorXd y = VectorXd::Zero(ns + static_cast<Eigen::Index>(ns) * width);
    for (int i = 0; i < ns; ++i) y(i) = z.x0[i];
    if (width) {
      Eigen::Map<MatrixXd> S(y.data() + ns, ns, nz);
      S.block(0, setup.state_offset(), ns, ns).setIdentity();
    }
    auto store = [&](int k) {
      out->states.col(k) = y.head(ns);
      if (width) {
        out->sensitivities.middleRows(static_cast<Eigen::Index>(k) * ns, ns) =
            Eigen::Map<const MatrixXd>(y.data() + ns, ns, nz);
      }
    };
    store(0);
    for (int k = 0; k < count; ++k) {
      held = first + k;
      for (int sub = 0; sub < setup.substeps; ++sub) {
        y = Rk4Step(derivative, k * setup.dt + sub * h, y, h);
      }
      if (model_failed || !Finite(y.head(ns))) {
        out->failure = FailureMessage(model_failed, failed_at, (k + 1) * setup.dt);
        return false;
      }
      store(k + 1);
    }
    out->ok = true;
    return true;
  }

  // ---- automatic differentiation: Jets through RK4 and the model, in chunks ----------
  std::vector<Jet> x_full(n), u(m), p(np), f(n);
  for (int chunk = 0; chunk * kJetStride < nz; ++chunk) {
    const int begin = chunk * kJetStride;
    auto seeded = [&](double value, int direction) {
      Jet jet(value);
      if (direction >= begin && direction < begin + kJetStride) jet.v[direction - begin] = 1.0;
      return jet;
    };
    for (int l = 0; l < np; ++l) p[l] = Jet(parameters[l]);
    for (int l = 0; l < nt; ++l) p[setup.free_parameters[l]] = seeded(z.theta[l], l);
    std::vector<Jet> delay_jet(m, Jet(0.0)), bias_jet(m, Jet(0.0));
    for (int l = 0; l < nd; ++l) delay_jet[setup.delayed_inputs[l]] = seeded(z.delays[l], setup.delay_offset() + l);
    for (int l = 0; l < nb; ++l) bias_jet[setup.bias_inputs[l]] += seeded(z.biases[l], setup.bias_offset() + l);
    double warm = model.InitialWarmStart(parameters.data());

    auto derivative = [&](double t, const JetVector& x) -> JetVector {
      const double s = clock.Index(t);
      for (int i = 0; i < n; ++i) {
        if (setup.states[i].kind != SignalRoute::kSimulated) x_full[i] = Jet(RouteValue(setup.states[i], s, held, false));
      }
      for (int i = 0; i < ns; ++i) x_full[setup.simulated_states[i]] = x(i);
      for (int j = 0; j < m; ++j) {
        const SignalRoute& route = setup.inputs[j];
        if (route.kind == SignalRoute::kConstant) {
          u[j] = Jet(route.constant);
        } else if (setup.hold_inputs) {
          u[j] = Jet(route.signal->Sample(held));
        } else {
          u[j] = route.signal->Evaluate(Jet(s) - delay_jet[j] / setup.dt);
        }
        u[j] += bias_jet[j];
      }
      fill_exogenous(s);
      JetVector dx(ns);
      if (!model.EvaluateJet(x_full.data(), u.data(), p.data(), exo.data(), &warm, f.data())) {
        if (!model_failed) failed_at = t;
        model_failed = true;
        for (int i = 0; i < ns; ++i) dx(i) = Jet(0.0);
        return dx;
      }
      for (int i = 0; i < ns; ++i) dx(i) = f[setup.simulated_states[i]];
      return dx;
    };

    JetVector x(ns);
    for (int i = 0; i < ns; ++i) x(i) = seeded(z.x0[i], setup.state_offset() + i);
    const int width = std::min(kJetStride, nz - begin);
    auto store = [&](int k) {
      for (int i = 0; i < ns; ++i) {
        if (chunk == 0) out->states(i, k) = x(i).a;
        for (int l = 0; l < width; ++l) {
          out->sensitivities(static_cast<Eigen::Index>(k) * ns + i, begin + l) = x(i).v[l];
        }
      }
    };
    store(0);
    for (int k = 0; k < count; ++k) {
      held = first + k;
      for (int sub = 0; sub < setup.substeps; ++sub) {
        x = Rk4Step(derivative, k * setup.dt + sub * h, x, h);
      }
      bool finite = true;
      for (int i = 0; i < ns; ++i) finite = finite && std::isfinite(x(i).a) && std::abs(x(i).a) < kDivergenceBound;
      if (model_failed || !finite) {
        out->failure = FailureMessage(model_failed, failed_at, (k + 1) * setup.dt);
        return false;
      }
      store(k + 1);
    }
  }
  out->ok = true;
  return true;
}

}  // namespace ident
}  // namespace heli
