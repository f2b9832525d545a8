// Fixed-size vector and matrix types of the helicopter plant in double: the flight
// library's (flight/types.h, sized from generated/helicopter/model_info.h) and the
// Jacobians' matrices.
#pragma once

#include <Eigen/Core>

#include "flight/types.h"

namespace heli {

using StateVector = flight::State<double>;
using InputVector = flight::Input<double>;
// Wind velocity [m/s]: NED components, then body-axis components (they add).
using WindVector = flight::Wind<double>;
using ParameterVector = flight::Parameters<double>;

using StateMatrix = Eigen::Matrix<double, kNumStates, kNumStates>;
using StateInputMatrix = Eigen::Matrix<double, kNumStates, kNumInputs>;
using StateParameterMatrix = Eigen::Matrix<double, kNumStates, kNumParameters>;
using StateWindMatrix = Eigen::Matrix<double, kNumStates, kNumWind>;

}  // namespace heli
