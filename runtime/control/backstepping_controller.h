// The adaptive backstepping controller of Zhou et al. 2017 on the ground side: the laws
// are the flight library's (flight/control/backstepping.h, which documents them, their derivative
// sources and guards); here the Controller interface the simulator and the tuner use,
// exceptions for the flight library's status codes, the log columns and the report of
// the virtual-control derivatives of every source side by side
// (runtime/control/backstepping_reports.cc).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "flight/control/backstepping.h"
#include "flight/control/backstepping_state_layout.h"
#include "generated/backstepping/model_info.h"
#include "runtime/control/controller.h"
#include "runtime/control/controller_types.h"
#include "runtime/control/mass_estimator.h"
#include "runtime/model/plant_types.h"

namespace heli {

using flight::BacksteppingSettings;
using flight::BacksteppingStateLayout;
using flight::CommandFilterOptions;
using flight::kMaxModelSourcePasses;
using flight::StateBlock;
using ControllerParameterVector = flight::ControllerParameters;
using ForceBalanceStep = flight::Backstepping<double>::ForceBalanceStep;

class BacksteppingController : public Controller {
 public:
  using Laws = flight::Backstepping<double>;
  using Evaluation = Laws::Evaluation;

  // Throws InputError for settings that make a law singular (see the guards).
  explicit BacksteppingController(const BacksteppingSettings& settings);

  std::string name() const override { return laws_.name(); }
  int num_internal_states() const override { return laws_.num_internal_states(); }
  // These throw NumericalError when the model source's inflow fails.
  InternalVector InitialInternalState(const StateVector& x0, const ReferenceSample& r0) const override;
  InputVector Output(double t, const StateVector& x, const InternalVector& z,
                     const ReferenceSample& reference) const override;
  void InternalDerivative(double t, const StateVector& x, const InternalVector& z, const ReferenceSample& reference,
                          const InputVector& applied, InternalVector* z_dot) const override;
  // One evaluation of the laws for both where the derivative source allows it (not the
  // model source, whose laws depend on the input acting).
  bool OutputAndDerivative(double t, const StateVector& x, const InternalVector& z, const ReferenceSample& reference,
                           double input_limit, InputVector* u, InternalVector* z_dot) const override;
  std::unique_ptr<flight::SampledController> MakeSampled(const flight::StepOptions& options,
                                                         Precision precision) const override;
  void AddLogColumns(const ControllerSnapshot& snapshot, LogRow* row) const override;

  const BacksteppingSettings& settings() const { return laws_.settings(); }
  // Where each internal state sits (flight/control/backstepping_state_layout.h).
  const BacksteppingStateLayout& layout() const { return laws_.layout(); }
  // The flight library's laws in double.
  const Laws& laws() const { return laws_; }

  // One evaluation of the laws (for tests and the derivative report); `acting` as
  // Laws::Evaluate's.  Throws NumericalError when the model source's inflow fails.
  Evaluation Evaluate(const StateVector& x, const InternalVector& z, const ReferenceSample& r,
                      const InputVector* acting = nullptr) const;

  // Collective that gives `thrust` in the design model at body velocity (u, v, w) [m/s].
  double CollectiveForThrust(double thrust, const Eigen::Vector3d& body_velocity) const {
    return laws_.CollectiveForThrust(thrust, body_velocity);
  }

  // Virtual controls, their derivatives from the filter, the analytic form, the full model
  // and the exact derivative along the trajectory: [alpha_v_n, alpha_v_e, alpha_r_p,
  // alpha_r_q, alpha_psi] (bs::virtual_control).  The reports (this, AddLogColumns) are in
  // backstepping_reports.cc.
  struct DerivativeReport {
    using Vector = Eigen::Matrix<double, bs::virtual_control::kSize, 1>;
    Vector value = Vector::Zero(), filter = Vector::Zero(), analytic = Vector::Zero(), model = Vector::Zero(),
           exact = Vector::Zero();
  };
  DerivativeReport Derivatives(const ControllerSnapshot& snapshot) const;

 private:
  DerivativeReport DerivativesFor(const ControllerSnapshot& snapshot, const Evaluation& e) const;

  Laws laws_;
};

}  // namespace heli
