// One classical fourth-order Runge-Kutta step, templated on the scalar type so that the
// same integrator runs in simulation (double) and inside Ceres cost functions (Jet).
//
//   x_next = Rk4Step(derivative, t, x, h);   derivative(t, x) returns x_dot
#pragma once

#include <Eigen/Core>

namespace heli {

template <typename Scalar, int N, typename Derivative>
Eigen::Matrix<Scalar, N, 1> Rk4Step(const Derivative& derivative, double t,
                                    const Eigen::Matrix<Scalar, N, 1>& x, double h) {
  const Scalar half(0.5 * h);
  const Eigen::Matrix<Scalar, N, 1> k1 = derivative(t, x);
  const Eigen::Matrix<Scalar, N, 1> k2 = derivative(t + 0.5 * h, (x + half * k1).eval());
  const Eigen::Matrix<Scalar, N, 1> k3 = derivative(t + 0.5 * h, (x + half * k2).eval());
  const Eigen::Matrix<Scalar, N, 1> k4 = derivative(t + h, (x + Scalar(h) * k3).eval());
  return x + Scalar(h / 6.0) * (k1 + Scalar(2.0) * k2 + Scalar(2.0) * k3 + k4);
}

}  // namespace heli
