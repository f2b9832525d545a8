// Small text helpers for messages and reports.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace heli {

// "a, b, c" (for "expected one of: ..." messages and lists in reports).
std::string JoinNames(const std::vector<std::string>& names);

// `value` with `precision` significant digits ("0.0463", "1.2e+03", "nan").
std::string FormatNumber(double value, int precision = 4);

// The 64-bit FNV-1a hash of `text`: fingerprints of inputs (a campaign's files and
// specification), the same on every machine.
std::uint64_t Fnv1a64(const std::string& text);

}  // namespace heli
