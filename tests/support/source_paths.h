// Paths of the source tree for tests that read shipped files (scenarios, parameters).
#pragma once

#include <string>

#ifndef HELI_SOURCE_DIR
#error "HELI_SOURCE_DIR must name the source tree"
#endif

namespace heli {
namespace testing {

inline std::string SourcePath(const std::string& relative) { return std::string(HELI_SOURCE_DIR) + "/" + relative; }

}  // namespace testing
}  // namespace heli
