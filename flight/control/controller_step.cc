#include "flight/control/controller_step.h"

#include <cmath>

#include "flight/rk4.h"

namespace heli {
namespace flight {

Status CheckStepOptions(const StepOptions& o, int num_internal_states) {
  const bool ok = std::isfinite(o.period_s) && o.period_s > 0.0 && o.substeps >= 1 && std::isfinite(o.input_limit) &&
                  o.input_limit > 0.0 && num_internal_states >= 0 && num_internal_states <= kMaxControllerStates;
  return ok ? Status::kOk : Status::kInvalidConfiguration;
}

template <typename Scalar>
Status ControllerStep<Scalar>::Reset(const State<Scalar>& x0, const Reference<Scalar>& r0) {
  have_sample_ = false;
  have_command_ = false;
  have_cached_ = false;
  health_ = kHealthy;
  const Status options = CheckStepOptions(options_, laws_.num_internal_states());
  if (!Ok(options)) return options;
  return laws_.InitialInternalState(x0, r0, &z_);
}

template <typename Scalar>
const Reference<Scalar>& ControllerStep<Scalar>::ReferenceAt(double time_s) {
  if (!have_cached_ || time_s != cached_time_s_) {
    cached_reference_ = reference_->At(time_s).template Cast<Scalar>();
    cached_time_s_ = time_s;
    have_cached_ = true;
  }
  return cached_reference_;
}

template <typename Scalar>
Status ControllerStep<Scalar>::Step(double t, const State<Scalar>& measured, const ReferenceSource& reference,
                                    Input<Scalar>* output, Input<Scalar>* command) {
  const Status sample = Output(t, measured, reference, output, command);
  if (!Ok(sample)) return sample;
  return Advance();
}

template <typename Scalar>
Status ControllerStep<Scalar>::Output(double t, const State<Scalar>& measured, const ReferenceSource& reference,
                                      Input<Scalar>* output, Input<Scalar>* command) {
  health_ = kHealthy;
  have_sample_ = false;
  time_s_ = t;
  reference_ = &reference;
  measured_ = measured;
  const Scalar limit(options_.input_limit);
  const Status status = laws_.OutputAndDerivative(measured_, z_, ReferenceAt(t), limit, output, &z_dot_at_sample_);
  if (!Ok(status)) {
    if (status == Status::kInflowNotConverged) health_ |= kInflowFailed;
    return status;
  }
  if (!output->allFinite()) {
    // Never a command: the last good one is held (zero before any), for the caller to send
    // while it decides.
    health_ |= kOutputNotFinite;
    if (have_command_) health_ |= kCommandHeld;
    *command = command_;
    return Status::kNotFinite;
  }
  command_ = ControllerLaws<Scalar>::Saturate(*output, limit);
  have_command_ = true;
  *command = command_;
  have_sample_ = true;
  return Status::kOk;
}

template <typename Scalar>
Status ControllerStep<Scalar>::Advance() {
  if (!have_sample_) return Status::kNotInitialized;
  have_sample_ = false;
  const int n = laws_.num_internal_states();
  if (n == 0) return Status::kOk;
  // The first stage of the first substep is the sample itself: its derivative came with
  // the output.
  bool at_sample = true;
  period_memory_.filled = false;
  Status status = Status::kOk;
  auto derivative = [&](double time_s, const InternalState<Scalar>& z) {
    if (at_sample) {
      at_sample = false;
      return z_dot_at_sample_;
    }
    InternalState<Scalar> z_dot(n);
    status = FirstFailure(
        status, laws_.InternalDerivativeInPeriod(measured_, z, ReferenceAt(time_s), command_, &period_memory_, &z_dot));
    return z_dot;
  };
  const double h = options_.period_s / options_.substeps;
  for (int s = 0; s < options_.substeps; ++s) z_ = Rk4Step(derivative, time_s_ + s * h, z_, h);
  if (status == Status::kInflowNotConverged) health_ |= kInflowFailed;
  if (!z_.allFinite()) health_ |= kInternalStateNotFinite;
  return status;
}

template class ControllerStep<double>;
template class ControllerStep<float>;

}  // namespace flight
}  // namespace heli
