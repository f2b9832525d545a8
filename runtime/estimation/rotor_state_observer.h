// The rotor-state observer in double: the flight library's (flight/estimation/rotor_state_observer.h,
// which documents it).
#pragma once

#include "flight/estimation/rotor_state_observer.h"

namespace heli {

using RotorStateObserver = flight::RotorStateObserver<double>;

}  // namespace heli
