// The helicopter plant: generated dynamics with the implicit inflow solved, and its
// total Jacobians.
//
// The generated Dynamics(x, u, p, wind, v_im) takes the induced velocity as an argument
// and InflowResidual(...) = 0 defines it.  Total derivatives through the inflow follow
// from the implicit-function theorem with the generated partials:
//   dv_im/dz = -(dg/dz) / (dg/dv_im),   df/dz|total = df/dz + df/dv_im * dv_im/dz.
// Nothing is differentiated through the Newton iterations.
#pragma once

#include <Eigen/Core>
#include <string>

#include "flight/inflow.h"
#include "generated/helicopter/dynamics.h"
#include "runtime/common/errors.h"
#include "runtime/model/plant_types.h"

namespace heli {

// f(x, u, p, wind) with the inflow solved from `inflow_guess`; the function whose total
// Jacobians PlantModel::Linearize returns.  Templated so that automatic differentiation
// through it is an independent reference.  Throws NumericalError if the inflow fails.
template <typename Scalar>
Eigen::Matrix<Scalar, kNumStates, 1> SolvedDynamics(const Eigen::Matrix<Scalar, kNumStates, 1>& x,
                                                    const Eigen::Matrix<Scalar, kNumInputs, 1>& u,
                                                    const Eigen::Matrix<Scalar, kNumParameters, 1>& p,
                                                    const Eigen::Matrix<Scalar, kNumWind, 1>& wind,
                                                    const Scalar& inflow_guess, Scalar* induced_velocity = nullptr,
                                                    const InflowSolverOptions& options = {}) {
  const InflowSolution<Scalar> inflow = SolveInflow(x, u, p, wind, inflow_guess, options);
  if (!inflow.converged) {
    throw NumericalError("main-rotor inflow did not converge (|g| = " + std::to_string(inflow.residual_n) +
                         " N after " + std::to_string(inflow.iterations) + " iterations)");
  }
  if (induced_velocity != nullptr) *induced_velocity = inflow.induced_velocity;
  return gen::helicopter::Dynamics(x, u, p, wind, inflow.induced_velocity);
}

// df_dz += df_dv_im * dv_im/dz with dv_im/dz = -dg_dz / dg_dv_im (implicit-function
// theorem).  Throws NumericalError if dg/dv_im is zero or not finite.
template <int N>
void AddInflowSensitivity(const StateVector& df_dv_im, double dg_dv_im, const Eigen::Matrix<double, 1, N>& dg_dz,
                          Eigen::Matrix<double, kNumStates, N>* df_dz) {
  if (!(std::abs(dg_dv_im) > 0.0) || !std::isfinite(dg_dv_im)) {
    throw NumericalError("inflow residual is singular in v_im (dg/dv_im = " + std::to_string(dg_dv_im) +
                         "); total Jacobian undefined");
  }
  df_dz->noalias() -= df_dv_im * (dg_dz / dg_dv_im);
}

// Main-rotor quantities at a solved inflow, for reports.
struct RotorReport {
  double thrust_n = 0.0;                 // T, positive up along the rotor shaft
  double induced_velocity_mps = 0.0;     // v_im
  double blade_velocity_mps = 0.0;       // w_b, eq. (10)
  double normal_air_velocity_mps = 0.0;  // w_r, eq. (9)
};

class PlantModel {
 public:
  explicit PlantModel(const ParameterVector& parameters, const InflowSolverOptions& options = {});

  const ParameterVector& parameters() const { return parameters_; }
  // For events that change the plant during a run (the airdrop changes the mass).
  void set_parameter(int index, double value) { parameters_(index) = value; }
  const InflowSolverOptions& inflow_options() const { return inflow_options_; }

  // v_im solving the inflow equation, Newton warm-started from `guess` [m/s].
  // Throws NumericalError if it does not converge.
  double SolveInflow(const StateVector& x, const InputVector& u, const WindVector& wind, double guess) const;

  // x_dot = f(x, u, wind).  `inflow` holds the warm start on entry and the solved v_im
  // on return (nullptr: start from the hover value).
  StateVector Derivative(const StateVector& x, const InputVector& u, const WindVector& wind,
                         double* inflow = nullptr) const;

  // f and the total Jacobians through the inflow; each output only when non-null.
  void Linearize(const StateVector& x, const InputVector& u, const WindVector& wind, double* inflow, StateVector* f,
                 StateMatrix* df_dx = nullptr, StateInputMatrix* df_du = nullptr, StateParameterMatrix* df_dp = nullptr,
                 StateWindMatrix* df_dwind = nullptr) const;

  RotorReport Rotor(const StateVector& x, const InputVector& u, const WindVector& wind, double induced_velocity) const;

 private:
  // SolveInflow with the attitude trigonometry of x given (shared by every iteration).
  double SolveInflowAt(const StateVector& x, const InputVector& u, const WindVector& wind,
                       const Eigen::Matrix<double, 6, 1>& attitude_trig, double guess) const;

  ParameterVector parameters_;
  InflowSolverOptions inflow_options_;
};

}  // namespace heli
