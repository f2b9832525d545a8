#include "runtime/control/controller_types.h"

namespace heli {
namespace {

constexpr DerivativeSource kDerivativeSources[] = {DerivativeSource::kFilter, DerivativeSource::kAnalytic,
                                                   DerivativeSource::kModel};
constexpr MassEstimator kMassEstimators[] = {MassEstimator::kLyapunov, MassEstimator::kForceBalance};
constexpr Precision kPrecisions[] = {Precision::kDouble, Precision::kFloat};

}  // namespace

const char* DerivativeSourceToString(DerivativeSource source) {
  switch (source) {
    case DerivativeSource::kFilter: return "filter";
    case DerivativeSource::kAnalytic: return "analytic";
    case DerivativeSource::kModel: return "model";
  }
  return "unknown";
}

bool StringToDerivativeSource(const std::string& name, DerivativeSource* source) {
  for (const DerivativeSource candidate : kDerivativeSources) {
    if (name == DerivativeSourceToString(candidate)) {
      *source = candidate;
      return true;
    }
  }
  return false;
}

std::vector<std::string> DerivativeSourceNames() {
  std::vector<std::string> names;
  for (const DerivativeSource s : kDerivativeSources) names.push_back(DerivativeSourceToString(s));
  return names;
}

const char* MassEstimatorToString(MassEstimator estimator) {
  switch (estimator) {
    case MassEstimator::kLyapunov: return "lyapunov";
    case MassEstimator::kForceBalance: return "force_balance";
  }
  return "unknown";
}

bool StringToMassEstimator(const std::string& name, MassEstimator* estimator) {
  for (const MassEstimator candidate : kMassEstimators) {
    if (name == MassEstimatorToString(candidate)) {
      *estimator = candidate;
      return true;
    }
  }
  return false;
}

std::vector<std::string> MassEstimatorNames() {
  std::vector<std::string> names;
  for (const MassEstimator m : kMassEstimators) names.push_back(MassEstimatorToString(m));
  return names;
}

const char* PrecisionToString(Precision precision) {
  switch (precision) {
    case Precision::kDouble: return "double";
    case Precision::kFloat: return "float";
  }
  return "unknown";
}

bool StringToPrecision(const std::string& name, Precision* precision) {
  for (const Precision candidate : kPrecisions) {
    if (name == PrecisionToString(candidate)) {
      *precision = candidate;
      return true;
    }
  }
  return false;
}

std::vector<std::string> PrecisionNames() {
  std::vector<std::string> names;
  for (const Precision p : kPrecisions) names.push_back(PrecisionToString(p));
  return names;
}

}  // namespace heli
