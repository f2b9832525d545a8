// Sample times: two closer than SampleTimeTolerance are the same instant.
#pragma once

#include <cmath>

namespace heli {
namespace flight {

// It absorbs the rounding of accumulated control-step times [s].
inline double SampleTimeTolerance(double t) { return 1e-9 * (std::abs(t) > 1.0 ? std::abs(t) : 1.0); }

}  // namespace flight
}  // namespace heli
