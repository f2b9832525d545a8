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

const char* HealthFlagName(int bit) {
  switch (bit) {
    case 0: return "inflow_failed";
    case 1: return "output_not_finite";
    case 2: return "internal_state_not_finite";
    case 3: return "aiding_rejected";
    case 4: return "estimator_failed";
    case 5: return "sensor_not_finite";
    case 6: return "imu_gap";
    case 7: return "dead_reckoning";
    case 8: return "saturated";
    case 9: return "no_reference";
    case 10: return "estimator_reset";
    case 11: return "command_held";
  }
  return "";
}

}  // namespace flight
}  // namespace heli
