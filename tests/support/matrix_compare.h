// Comparison of Jacobians with a relative tolerance per column: entry (i, j) of `actual`
// must be within tol * (|expected(i, j)| + max_i |expected(i, j)|) of `expected`.
// Scaling by the column makes the check independent of each variable's unit.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>
#include <string>

namespace heli {
namespace testing {

template <typename A, typename B>
::testing::AssertionResult ColumnRelativeNear(const A& actual, const B& expected, double tol) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure() << "shape mismatch";
  }
  for (int j = 0; j < expected.cols(); ++j) {
    const double column_scale = expected.col(j).cwiseAbs().maxCoeff();
    for (int i = 0; i < expected.rows(); ++i) {
      const double bound = tol * (std::abs(expected(i, j)) + column_scale) + 1e-300;
      const double error = std::abs(actual(i, j) - expected(i, j));
      if (!(error <= bound)) {
        return ::testing::AssertionFailure()
               << "entry (" << i << ", " << j << "): actual " << actual(i, j) << ", expected " << expected(i, j)
               << ", error " << error << " > bound " << bound;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace testing
}  // namespace heli
