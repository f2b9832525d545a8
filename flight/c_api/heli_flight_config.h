// The C config (flight/c_api/heli_flight.h) from the flight library's C++ settings, for
// ground tools that build a config from what the simulator flies (firmware/trace/): the
// inverse of the adapter's conversions, kept beside them in heli_flight.cc.  C++ only.
#pragma once

#include "flight/c_api/heli_flight.h"
#include "flight/control/backstepping.h"
#include "flight/control/controller_step.h"
#include "flight/control/pid.h"
#include "flight/estimation/state_estimator.h"

namespace heli {
namespace flight {

// Each fills its part of `config` (the rest is left as it is).
void FillConfig(const StepOptions& step, heli_flight_config* config);
void FillConfig(const PidGains& gains, heli_flight_config* config);
// The backstepping settings, their design parameters included.
void FillConfig(const BacksteppingSettings& settings, heli_flight_config* config);
// The EKF's options, the output stage and the observer's substeps (not its parameters:
// the design parameters are the backstepping settings' or set directly).
void FillConfig(const StateEstimatorOptions& options, heli_flight_config* config);

}  // namespace flight
}  // namespace heli
