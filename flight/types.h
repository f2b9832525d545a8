// Fixed-size vector types of the flight library, templated on the Scalar it runs in
// (double on the ground and in the simulator, float on a flight computer), sized from the
// generated model descriptions (generated/helicopter/model_info.h).  The runtime's
// double types (runtime/model/plant_types.h) are these with Scalar = double.
#pragma once

#include <Eigen/Core>

#include "generated/helicopter/model_info.h"

namespace heli {

namespace plant = gen::helicopter;

inline constexpr int kNumStates = plant::state::kSize;
inline constexpr int kNumInputs = plant::input::kSize;
inline constexpr int kNumWind = plant::wind::kSize;
inline constexpr int kNumParameters = plant::parameter::kSize;

namespace flight {

template <typename Scalar>
using State = Eigen::Matrix<Scalar, kNumStates, 1>;
template <typename Scalar>
using Input = Eigen::Matrix<Scalar, kNumInputs, 1>;
// Wind velocity [m/s]: NED components, then body-axis components (they add).
template <typename Scalar>
using Wind = Eigen::Matrix<Scalar, kNumWind, 1>;
template <typename Scalar>
using Parameters = Eigen::Matrix<Scalar, kNumParameters, 1>;
template <typename Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

}  // namespace flight
}  // namespace heli
