#include "flight/status.h"

namespace heli {
namespace flight {

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kInvalidConfiguration: return "the configuration is invalid";
    case Status::kInvalidInput: return "an input is out of order or out of range";
    case Status::kNotFinite: return "a computed value is not finite";
    case Status::kInflowNotConverged: return "the main-rotor inflow of the controller's model did not converge";
    case Status::kNotPositiveDefinite: return "a covariance is not positive definite";
    case Status::kNotInitialized: return "used before its initialisation";
  }
  return "unknown status";
}

}  // namespace flight
}  // namespace heli
