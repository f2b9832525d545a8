// How the flight computer runs a controller (flight/control/controller.h): sampled every control
// period, its output saturated and held, its internal states advanced over the period.
//
// At the sample t: u = Output(x, z(t), r(t)) and the command c = saturate(u).  Then z goes
// from t to t + period by `substeps` classical RK4 steps of dz/dt = InternalDerivative(x,
// z, r(tau), c), with the measured state x and the command c held and the reference
// evaluated at each RK4 stage (tau = t, t + h/2, t + h, ...).  This is the continuous-time
// controller the laws describe, discretised as the simulator integrated it between samples
// when the controller read a held estimate: the same RK4 over the same substeps, the first
// stage's evaluation shared with the output's where the laws allow
// (ControllerLaws::OutputAndDerivative).  docs/flight.md gives the choice and its
// alternatives.
//
// Output() and Advance() are the two halves of Step(): the simulator calls Output at the
// sample and Advance while it integrates the plant over the period, so that a failure is
// reported at the same time as the plant's.  No allocation, no exceptions.
#pragma once

#include "flight/control/controller.h"
#include "flight/control/reference.h"
#include "flight/status.h"

namespace heli {
namespace flight {

struct StepOptions {
  double period_s = 0.01;    // control period [s]
  int substeps = 2;          // RK4 steps of the internal states per period (>= 1)
  double input_limit = 1.0;  // commands saturated to [-limit, limit]
};

// kOk, or kInvalidConfiguration for a period, substep count or limit that cannot step.
Status CheckStepOptions(const StepOptions& options, int num_internal_states);

template <typename Scalar>
class ControllerStep {
 public:
  // `laws` must outlive the step.
  ControllerStep(const ControllerLaws<Scalar>& laws, const StepOptions& options) : laws_(laws), options_(options) {}

  // z from the first measurement and reference (before the first sample).
  Status Reset(const State<Scalar>& x0, const Reference<Scalar>& r0);

  // One control sample at t [s]: Output, then Advance.
  Status Step(double t, const State<Scalar>& measured, const ReferenceSource& reference, Input<Scalar>* output,
              Input<Scalar>* command);

  // The output at the sample t (before saturation) and the saturated command.
  // kNotFinite when the output is not finite: the command is then the last good one held
  // (zero before any; health kOutputNotFinite, and kCommandHeld when one was held).
  Status Output(double t, const State<Scalar>& measured, const ReferenceSource& reference, Input<Scalar>* output,
                Input<Scalar>* command);
  // z advanced from the last Output's sample to the next, with its measurement and command
  // held.  Sets kInternalStateNotFinite when z stops being finite.
  Status Advance();

  const InternalState<Scalar>& internal_state() const { return z_; }
  // The flags of the last sample (Output and Advance).
  HealthFlags health() const { return health_; }
  const StepOptions& options() const { return options_; }

 private:
  // The reference at `time_s`, in Scalar, evaluated once per distinct time.
  const Reference<Scalar>& ReferenceAt(double time_s);

  const ControllerLaws<Scalar>& laws_;
  StepOptions options_;
  InternalState<Scalar> z_;
  // The last Output's sample, held over the period.
  double time_s_ = 0.0;
  const ReferenceSource* reference_ = nullptr;
  State<Scalar> measured_ = State<Scalar>::Zero();
  Input<Scalar> command_ = Input<Scalar>::Zero();
  InternalState<Scalar> z_dot_at_sample_;
  PeriodMemory<Scalar> period_memory_;  // the laws', over one Advance
  bool have_sample_ = false;
  bool have_command_ = false;  // command_ holds a good (finite) command
  double cached_time_s_ = 0.0;
  bool have_cached_ = false;
  Reference<Scalar> cached_reference_;
  HealthFlags health_ = kHealthy;
};

extern template class ControllerStep<double>;
extern template class ControllerStep<float>;

}  // namespace flight
}  // namespace heli
