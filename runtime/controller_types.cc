#include "runtime/controller_types.h"

namespace heli {
namespace {

constexpr DerivativeSource kDerivativeSources[] = {DerivativeSource::kFilter, DerivativeSource::kAnalytic,
                                                   DerivativeSource::kModel};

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

}  // namespace heli
