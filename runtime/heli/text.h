// Small text helpers for messages and reports.
#pragma once

#include <string>
#include <vector>

namespace heli {

// "a, b, c" (for "expected one of: ..." messages and lists in reports).
std::string JoinNames(const std::vector<std::string>& names);

}  // namespace heli
