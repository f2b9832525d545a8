// One classical fourth-order Runge-Kutta step, generic in the vector type: fixed-size or
// fixed-capacity Eigen vectors of double or float (the simulator, the flight library's
// controller step and rotor observer) or ceres::Jet (inside Ceres cost functions).  No
// allocation for fixed-size and fixed-capacity vectors.
//
//   x_next = Rk4Step(derivative, t, x, h);   derivative(t, x) returns x_dot
#pragma once

#include <Eigen/Core>

namespace heli {

template <typename Vector, typename Derivative>
Vector Rk4Step(const Derivative& derivative, double t, const Vector& x, double h) {
  using Scalar = typename Vector::Scalar;
  const Scalar half(0.5 * h);
  const Vector k1 = derivative(t, x);
  const Vector k2 = derivative(t + 0.5 * h, Vector(x + half * k1));
  const Vector k3 = derivative(t + 0.5 * h, Vector(x + half * k2));
  const Vector k4 = derivative(t + h, Vector(x + Scalar(h) * k3));
  return x + Scalar(h / 6.0) * (k1 + Scalar(2.0) * k2 + Scalar(2.0) * k3 + k4);
}

}  // namespace heli
