// What a controller is asked to follow at one instant: position and heading with their
// time derivatives (runtime/simulation/reference_trajectory.h evaluates them); the flight
// library's reference (flight/control/reference.h) in double.
#pragma once

#include "flight/control/reference.h"

namespace heli {

using ReferenceSample = flight::Reference<double>;

}  // namespace heli
