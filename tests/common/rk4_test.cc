// The RK4 step: exact on polynomials up to degree 4 in t, fourth-order convergence on a
// linear oscillator, and the same code runs with ceres::Jet.
#include "flight/rk4.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

namespace heli {
namespace {

TEST(Rk4Test, ExactForQuarticTimeDependence) {
  // x' = 4 t^3 has x(t) = t^4; one RK4 step (Simpson's rule in t) is exact.
  const auto derivative = [](double t, const Eigen::Matrix<double, 1, 1>&) {
    return Eigen::Matrix<double, 1, 1>(4.0 * t * t * t);
  };
  const Eigen::Matrix<double, 1, 1> x0(0.0);
  EXPECT_NEAR(Rk4Step(derivative, 0.0, x0, 2.0)(0), 16.0, 1e-12);
}

TEST(Rk4Test, FourthOrderOnAnOscillator) {
  // x'' = -x; error after 10 s falls 16 times when the step halves.
  const auto derivative = [](double, const Eigen::Vector2d& x) { return Eigen::Vector2d(x(1), -x(0)); };
  double previous_error = 0.0;
  for (const double h : {0.04, 0.02, 0.01}) {
    Eigen::Vector2d x(1.0, 0.0);
    const int steps = static_cast<int>(std::lround(10.0 / h));
    for (int k = 0; k < steps; ++k) x = Rk4Step(derivative, k * h, x, h);
    const double error = std::abs(x(0) - std::cos(10.0));
    if (previous_error > 0.0) {
      EXPECT_NEAR(previous_error / error, 16.0, 0.5) << "h " << h;
    }
    previous_error = error;
  }
}

TEST(Rk4Test, RunsWithJets) {
  using Jet = ceres::Jet<double, 1>;
  // x' = -k x with k a Jet: d x(T)/dk = -T exp(-k T).
  const Jet k(2.0, 0);
  const auto derivative = [&](double, const Eigen::Matrix<Jet, 1, 1>& x) {
    return Eigen::Matrix<Jet, 1, 1>(-k * x(0));
  };
  Eigen::Matrix<Jet, 1, 1> x(Jet(1.0));
  for (int i = 0; i < 100; ++i) x = Rk4Step(derivative, 0.01 * i, x, 0.01);
  EXPECT_NEAR(x(0).a, std::exp(-2.0), 1e-9);
  EXPECT_NEAR(x(0).v(0), -std::exp(-2.0), 1e-8);
}

}  // namespace
}  // namespace heli
