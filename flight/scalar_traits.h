// The double value of a Scalar that may be float, double or a ceres::Jet, for convergence
// tests and branches inside code templated on Scalar.  Written without Ceres' headers: a
// Jet is anything with a scalar part `.a`, so the flight library's headers do not need Ceres.
#pragma once

namespace heli {

inline double ScalarPart(double value) { return value; }
inline double ScalarPart(float value) { return value; }

template <typename Jet>
double ScalarPart(const Jet& value) {
  return ScalarPart(value.a);
}

}  // namespace heli
