// The double value of a Scalar that may be a ceres::Jet, for convergence tests and
// branches inside code templated on Scalar.
#pragma once

#include <ceres/jet.h>

namespace heli {

inline double ScalarPart(double value) { return value; }

template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& value) {
  return ScalarPart(value.a);
}

}  // namespace heli
