// The RK4 step lives in the flight library (flight/rk4.h), which the runtime builds on;
// this path stays for the identification code that includes it.
#pragma once

#include "flight/rk4.h"
