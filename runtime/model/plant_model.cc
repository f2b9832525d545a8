#include "runtime/model/plant_model.h"

#include <cmath>

#include "generated/helicopter/dynamics_hoisted.h"
#include "generated/helicopter/dynamics_jacobians.h"
#include "generated/helicopter/inflow_residual_jacobians.h"
#include "generated/helicopter/rotor_outputs.h"

namespace heli {

PlantModel::PlantModel(const ParameterVector& parameters, const InflowSolverOptions& options)
    : parameters_(parameters), inflow_options_(options) {}

double PlantModel::SolveInflow(const StateVector& x, const InputVector& u, const WindVector& wind, double guess) const {
  return SolveInflowAt(x, u, wind, AttitudeTrig(x), guess);
}

double PlantModel::SolveInflowAt(const StateVector& x, const InputVector& u, const WindVector& wind,
                                 const Eigen::Matrix<double, 6, 1>& attitude_trig, double guess) const {
  // The attitude does not change between the iterations: its sines and cosines are computed
  // once (three sincos per call instead of three per iteration), the same values to the bit.
  const InflowSolution<double> inflow =
      SolveInflowHoisted(x, u, parameters_, wind, attitude_trig, guess, inflow_options_);
  if (!inflow.converged) {
    throw NumericalError("main-rotor inflow did not converge: |g| = " + std::to_string(inflow.residual_n) +
                         " N after " + std::to_string(inflow.iterations) + " iterations (tolerance " +
                         std::to_string(inflow_options_.residual_tolerance_n) + " N)");
  }
  return inflow.induced_velocity;
}

StateVector PlantModel::Derivative(const StateVector& x, const InputVector& u, const WindVector& wind,
                                   double* inflow) const {
  const double guess = inflow != nullptr ? *inflow : HoverInducedVelocity(parameters_);
  const Eigen::Matrix<double, 6, 1> trig = AttitudeTrig(x);  // shared by the inflow and the dynamics
  const double v_im = SolveInflowAt(x, u, wind, trig, guess);
  if (inflow != nullptr) *inflow = v_im;
  return gen::helicopter::DynamicsHoisted<double>(x, u, parameters_, wind, v_im, trig);
}

void PlantModel::Linearize(const StateVector& x, const InputVector& u, const WindVector& wind, double* inflow,
                           StateVector* f, StateMatrix* df_dx, StateInputMatrix* df_du, StateParameterMatrix* df_dp,
                           StateWindMatrix* df_dwind) const {
  const double guess = inflow != nullptr ? *inflow : HoverInducedVelocity(parameters_);
  const double v_im = SolveInflow(x, u, wind, guess);
  if (inflow != nullptr) *inflow = v_im;

  StateVector df_dv_im;
  gen::helicopter::DynamicsJacobians<double>(x, u, parameters_, wind, v_im, f, df_dx, df_du, df_dp, df_dwind,
                                             &df_dv_im);
  if (df_dx == nullptr && df_du == nullptr && df_dp == nullptr && df_dwind == nullptr) return;

  double dg_dv_im = 0.0;
  Eigen::Matrix<double, 1, kNumStates> dg_dx;
  Eigen::Matrix<double, 1, kNumInputs> dg_du;
  Eigen::Matrix<double, 1, kNumParameters> dg_dp;
  Eigen::Matrix<double, 1, kNumWind> dg_dwind;
  gen::helicopter::InflowResidualJacobians<double>(x, u, parameters_, wind, v_im, &dg_dv_im, df_dx ? &dg_dx : nullptr,
                                                   df_du ? &dg_du : nullptr, df_dp ? &dg_dp : nullptr,
                                                   df_dwind ? &dg_dwind : nullptr);
  if (df_dx != nullptr) AddInflowSensitivity(df_dv_im, dg_dv_im, dg_dx, df_dx);
  if (df_du != nullptr) AddInflowSensitivity(df_dv_im, dg_dv_im, dg_du, df_du);
  if (df_dp != nullptr) AddInflowSensitivity(df_dv_im, dg_dv_im, dg_dp, df_dp);
  if (df_dwind != nullptr) AddInflowSensitivity(df_dv_im, dg_dv_im, dg_dwind, df_dwind);
}

RotorReport PlantModel::Rotor(const StateVector& x, const InputVector& u, const WindVector& wind,
                              double induced_velocity) const {
  const Eigen::Vector3d rotor = gen::helicopter::RotorOutputs<double>(x, u, parameters_, wind, induced_velocity);
  RotorReport report;
  report.thrust_n = rotor(0);
  report.induced_velocity_mps = induced_velocity;
  report.blade_velocity_mps = rotor(1);
  report.normal_air_velocity_mps = rotor(2);
  return report;
}

}  // namespace heli
