// Enumerations of controller choices that cross a boundary (scenario files, the command
// line, JSON), each with a pair of functions in the style of Ceres' types.h:
// XToString gives the name used in files; StringToX parses it and returns false for an
// unknown name (the caller reports it with the file, line and key and the list of names).
// The enumerations themselves are the flight library's (flight/control/controller_types.h).
#pragma once

#include <string>
#include <vector>

#include "flight/control/controller_types.h"

namespace heli {

using flight::DerivativeSource;
using flight::MassEstimator;
using flight::NetworkKind;
using flight::Precision;

const char* DerivativeSourceToString(DerivativeSource source);
bool StringToDerivativeSource(const std::string& name, DerivativeSource* source);
// Every name StringToDerivativeSource accepts, in declaration order.
std::vector<std::string> DerivativeSourceNames();

const char* MassEstimatorToString(MassEstimator estimator);
bool StringToMassEstimator(const std::string& name, MassEstimator* estimator);
std::vector<std::string> MassEstimatorNames();

// `double` or `float`: the flight library's build the loop flies (simulation.flight.precision).
const char* PrecisionToString(Precision precision);
bool StringToPrecision(const std::string& name, Precision* precision);
std::vector<std::string> PrecisionNames();

}  // namespace heli
