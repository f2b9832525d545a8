// Angles: wrapping into one turn, in the Scalar the caller computes in.
#pragma once

#include <cmath>

namespace heli {

// pi to double precision (M_PI is not standard C++, and newlib hides it in strict modes).
inline constexpr double kPi = 3.14159265358979323846;

// Angle wrapped into (-pi, pi].
template <typename Scalar>
Scalar WrapAngle(Scalar angle) {
  using std::remainder;
  const Scalar wrapped = remainder(angle, Scalar(2.0 * kPi));  // in [-pi, pi]
  return wrapped == -Scalar(kPi) ? Scalar(kPi) : wrapped;
}

}  // namespace heli
