// Angles: wrapping into one turn, in the Scalar the caller computes in.
#pragma once

#include <cmath>

namespace heli {

// pi to double precision (M_PI is not standard C++, and newlib hides it in strict modes).
inline constexpr double kPi = 3.14159265358979323846;

// Angle wrapped into (-pi, pi].  One already in [-pi, pi] is its own remainder (the
// nearest integer to the quotient, ties to even, is 0: Scalar(2 pi) is exactly twice
// Scalar(pi)), so it skips the call: the same value, and the PID's heading error at
// every RK4 stage mostly is one.
template <typename Scalar>
Scalar WrapAngle(Scalar angle) {
  using std::remainder;
  const Scalar pi(kPi);
  const Scalar wrapped = (angle <= pi && angle >= -pi) ? angle : remainder(angle, Scalar(2.0 * kPi));  // in [-pi, pi]
  return wrapped == -pi ? pi : wrapped;
}

}  // namespace heli
