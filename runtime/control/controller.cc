#include "runtime/control/controller.h"

#include "runtime/common/errors.h"

namespace heli {

std::unique_ptr<flight::SampledController> Controller::MakeSampled(const flight::StepOptions&, Precision) const {
  return nullptr;
}

void ThrowIfFailed(flight::Status status, const std::string& controller) {
  if (!flight::Ok(status)) throw NumericalError(controller + ": " + flight::StatusName(status));
}

}  // namespace heli
