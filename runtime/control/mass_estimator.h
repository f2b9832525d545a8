// The force-balance mass estimator's options on the ground side: the estimator itself is
// the flight library's (flight/control/mass_estimator.h); here its gains table (the keys of a
// backstepping controller's gains file) and their validation.
#pragma once

#include "flight/control/mass_estimator.h"
#include "runtime/common/option_table.h"

namespace heli {

using flight::ForceBalanceOptions;
using ForceBalanceEstimator = flight::ForceBalanceEstimator<double>;

// The force-balance estimator's options by their gains-file keys (in a backstepping
// controller's gains, beside its own); gravity_mps2 is the design model's, not a gain.
const OptionTable& ForceBalanceOptionTable();

// Throws InputError naming the gain when an option is outside its declared range.
void CheckForceBalanceOptions(const ForceBalanceOptions& options);

}  // namespace heli
