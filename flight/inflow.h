// Solve of the implicit main-rotor inflow: find the induced velocity v_im with
// g(x, u, p, wind, v_im) = 0, where g [N] is the generated InflowResidual (momentum
// thrust minus blade-element thrust, strictly increasing in v_im outside the
// vortex-ring state).
//
// Newton's method warm-started from the previous solution (two iterations on average
// after a simulation step, tests/model/inflow_test.cc), with a backtracking line search and, should Newton fail
// (vortex-ring state, where g is not monotonic), a bracketing bisection.  Converged means |g| <= residual_tolerance_n.
//
// Templated on Scalar so that the same solve runs in float on a flight computer (the
// backstepping controller's model derivative source, flight/control/backstepping.h) and with
// ceres::Jet: iterating Newton in Jet arithmetic converges the derivative part too, which
// gives an automatic-differentiation reference for the implicit-function-theorem
// Jacobians of the runtime.  No allocation, no exceptions: a failed solve is
// `converged = false`.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "flight/angles.h"
#include "flight/scalar_traits.h"
#include "flight/types.h"
#include "generated/helicopter/inflow_residual.h"
#include "generated/helicopter/inflow_residual_hoisted.h"

namespace heli {

struct InflowSolverOptions {
  double residual_tolerance_n = 1e-9;  // |g| at convergence [N]
  int max_iterations = 60;
};

// The tolerance a Scalar can reach: 1e-9 N in double; in float (about 7 digits on a
// thrust of tens of newtons, rounding alone leaves |g| near 1e-5 N) 1e-3 N.
template <typename Scalar>
InflowSolverOptions InflowSolverOptionsFor() {
  InflowSolverOptions options;
  if (sizeof(Scalar) < sizeof(double)) options.residual_tolerance_n = 1e-3;
  return options;
}

// Induced velocity of ideal hover, sqrt(m g / (2 rho pi R^2)) [m/s]: a first guess.
template <typename Scalar>
Scalar HoverInducedVelocity(const flight::Parameters<Scalar>& p) {
  using std::sqrt;
  const Scalar disk_area = Scalar(kPi) * p(plant::parameter::kRotorRadius) * p(plant::parameter::kRotorRadius);
  const Scalar weight = p(plant::parameter::kMass) * p(plant::parameter::kGravity);
  return sqrt(weight / (Scalar(2.0) * p(plant::parameter::kAirDensity) * disk_area));
}

template <typename Scalar>
struct InflowSolution {
  Scalar induced_velocity{};  // v_im [m/s], positive down through the disk
  int iterations = 0;
  double residual_n = std::numeric_limits<double>::quiet_NaN();  // |g| at the solution
  bool converged = false;
};

// One function of about 90 lines on purpose: the Newton iteration and its bisection
// fallback share the iterate, the residual and its derivative (and, for Jets, the
// derivative parts that the final Newton step converges); split, each part would take
// and return all of them.  It is the hot path of every plant evaluation.
// `residual(v, &g, &dg)` evaluates g and dg/dv_im at v (SolveInflow below: the generated
// InflowResidual; runtime/model/plant_model.cc: the same with the attitude trigonometry shared).
template <typename Scalar, typename Residual>
InflowSolution<Scalar> SolveInflowWith(const Residual& residual, const Scalar& initial_guess,
                                       const InflowSolverOptions& options = {}) {
  using std::abs;
  InflowSolution<Scalar> solution;

  Scalar v = std::isfinite(ScalarPart(initial_guess)) ? initial_guess : Scalar(0);
  Scalar g, dg;
  residual(v, &g, &dg);
  bool newton_failed = false;
  for (int it = 0; it < options.max_iterations; ++it) {
    solution.iterations = it;
    const double g0 = std::abs(ScalarPart(g));
    if (!std::isfinite(g0)) return solution;
    if (g0 <= options.residual_tolerance_n) {
      // One more Newton step: it changes the value by less than the tolerance and
      // converges the derivative part when Scalar is a Jet.
      v = v - g / dg;
      residual(v, &g, &dg);
      solution.induced_velocity = v;
      solution.residual_n = std::abs(ScalarPart(g));
      solution.converged = solution.residual_n <= options.residual_tolerance_n;
      return solution;
    }
    if (!(ScalarPart(dg) > 0.0)) {
      newton_failed = true;
      break;
    }
    // Newton step with backtracking on |g|.
    Scalar step = -g / dg;
    Scalar v_new = v + step, g_new, dg_new;
    residual(v_new, &g_new, &dg_new);
    int halvings = 0;
    while (!(std::abs(ScalarPart(g_new)) < g0) && halvings < 30) {
      step = step * Scalar(0.5);
      v_new = v + step;
      residual(v_new, &g_new, &dg_new);
      ++halvings;
    }
    if (halvings == 30) {
      newton_failed = true;
      break;
    }
    v = v_new;
    g = g_new;
    dg = dg_new;
  }
  if (!newton_failed) return solution;  // iteration limit reached

  // Bisection on a bracket: g -> -inf as v -> -inf and g -> +inf as v -> +inf.
  Scalar lo = v, hi = v, g_lo = g, g_hi = g;
  double width = 1.0;
  for (int k = 0; k < 60 && !(ScalarPart(g_lo) < 0.0); ++k, width *= 2.0) {
    lo = v - Scalar(width);
    residual(lo, &g_lo, &dg);
  }
  width = 1.0;
  for (int k = 0; k < 60 && !(ScalarPart(g_hi) > 0.0); ++k, width *= 2.0) {
    hi = v + Scalar(width);
    residual(hi, &g_hi, &dg);
  }
  if (!(ScalarPart(g_lo) < 0.0 && ScalarPart(g_hi) > 0.0)) return solution;
  for (int it = 0; it < 200; ++it) {
    const Scalar mid = (lo + hi) * Scalar(0.5);
    residual(mid, &g, &dg);
    ++solution.iterations;
    if (std::abs(ScalarPart(g)) <= options.residual_tolerance_n || ScalarPart(hi) - ScalarPart(lo) < 1e-15) {
      // A final Newton step (if the slope allows) converges Jet derivative parts.
      Scalar v_final = mid;
      if (ScalarPart(dg) != 0.0) {
        Scalar g_final, dg_final;
        const Scalar candidate = mid - g / dg;
        residual(candidate, &g_final, &dg_final);
        if (std::abs(ScalarPart(g_final)) <= std::abs(ScalarPart(g))) {
          v_final = candidate;
          g = g_final;
        }
      }
      solution.induced_velocity = v_final;
      solution.residual_n = std::abs(ScalarPart(g));
      solution.converged = solution.residual_n <= options.residual_tolerance_n;
      return solution;
    }
    if (ScalarPart(g) < 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return solution;
}

// cos and sin of roll, pitch and yaw, the `attitude_trig` of the generated *Hoisted
// functions (InflowResidualHoisted, DynamicsHoisted): computed once per state, as the
// generated InflowResidual and Dynamics compute them (the same values to the bit).  Out
// of line: inlined into PlantModel::Derivative (GCC then calls sincos) the ideal PID loop
// measured 4 % slower (BM_ClosedLoopSim/pid).
template <typename Scalar>
[[gnu::noinline]] Eigen::Matrix<Scalar, 6, 1> AttitudeTrig(const Eigen::Matrix<Scalar, kNumStates, 1>& x) {
  using std::cos;
  using std::sin;
  Eigen::Matrix<Scalar, 6, 1> trig;
  trig << cos(x(plant::state::kRoll)), sin(x(plant::state::kRoll)), cos(x(plant::state::kPitch)),
      sin(x(plant::state::kPitch)), cos(x(plant::state::kYaw)), sin(x(plant::state::kYaw));
  return trig;
}

// SolveInflow with the attitude's trigonometry given (three sincos per solve instead of
// three per residual) and the residual inlined at each of its evaluations (flatten), so
// that the compiler computes the terms that do not depend on v_im once, outside the
// iterations: the same operations on the same values as SolveInflow, the same bits.
template <typename Scalar>
[[gnu::flatten]] InflowSolution<Scalar> SolveInflowHoisted(const Eigen::Matrix<Scalar, kNumStates, 1>& x,
                                                           const Eigen::Matrix<Scalar, kNumInputs, 1>& u,
                                                           const Eigen::Matrix<Scalar, kNumParameters, 1>& p,
                                                           const Eigen::Matrix<Scalar, kNumWind, 1>& wind,
                                                           const Eigen::Matrix<Scalar, 6, 1>& attitude_trig,
                                                           const Scalar& initial_guess,
                                                           const InflowSolverOptions& options = {}) {
  return SolveInflowWith<Scalar>(
      [&](const Scalar& v, Scalar* g, Scalar* dg) {
        gen::helicopter::InflowResidualHoisted<Scalar>(x, u, p, wind, v, attitude_trig, g, dg);
      },
      initial_guess, options);
}

template <typename Scalar>
InflowSolution<Scalar> SolveInflow(const Eigen::Matrix<Scalar, kNumStates, 1>& x,
                                   const Eigen::Matrix<Scalar, kNumInputs, 1>& u,
                                   const Eigen::Matrix<Scalar, kNumParameters, 1>& p,
                                   const Eigen::Matrix<Scalar, kNumWind, 1>& wind, const Scalar& initial_guess,
                                   const InflowSolverOptions& options = {}) {
  return SolveInflowWith<Scalar>(
      [&](const Scalar& v, Scalar* g, Scalar* dg) { gen::helicopter::InflowResidual(x, u, p, wind, v, g, dg); },
      initial_guess, options);
}

}  // namespace heli
