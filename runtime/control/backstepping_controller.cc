#include "runtime/control/backstepping_controller.h"

#include "runtime/common/errors.h"

namespace heli {

BacksteppingController::BacksteppingController(const BacksteppingSettings& settings) : laws_(settings) {
  if (const char* problem = flight::BacksteppingSettingsProblem(settings)) {
    throw InputError(std::string("backstepping: ") + problem);
  }
}

InternalVector BacksteppingController::InitialInternalState(const StateVector& x0, const ReferenceSample& r0) const {
  InternalVector z;
  ThrowIfFailed(laws_.InitialInternalState(x0, r0, &z), name());
  return z;
}

BacksteppingController::Evaluation BacksteppingController::Evaluate(const StateVector& x, const InternalVector& z,
                                                                    const ReferenceSample& r,
                                                                    const InputVector* acting) const {
  Evaluation e = laws_.Evaluate(x, z, r, acting);
  ThrowIfFailed(e.status, name());
  return e;
}

InputVector BacksteppingController::Output(double, const StateVector& x, const InternalVector& z,
                                           const ReferenceSample& r) const {
  InputVector u;
  ThrowIfFailed(laws_.Output(x, z, r, &u), name());
  return u;
}

void BacksteppingController::InternalDerivative(double, const StateVector& x, const InternalVector& z,
                                                const ReferenceSample& r, const InputVector& applied,
                                                InternalVector* z_dot) const {
  ThrowIfFailed(laws_.InternalDerivative(x, z, r, applied, z_dot), name());
}

bool BacksteppingController::OutputAndDerivative(double t, const StateVector& x, const InternalVector& z,
                                                 const ReferenceSample& r, double input_limit, InputVector* u,
                                                 InternalVector* z_dot) const {
  if (flight::Ok(laws_.OutputAndDerivative(x, z, r, input_limit, u, z_dot))) return true;
  // A failure is reported where the two calls report it: the output's here, the
  // derivative's when the simulator evaluates it.
  *u = Output(t, x, z, r);
  return false;
}

std::unique_ptr<flight::SampledController> BacksteppingController::MakeSampled(const flight::StepOptions& options,
                                                                               Precision precision) const {
  return MakeSampledLaws<flight::Backstepping>(options, precision, laws_.settings());
}

}  // namespace heli
