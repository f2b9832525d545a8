// Numbers and name lists as identification writes them into messages and reports.
#pragma once

#include <string>
#include <vector>

namespace heli {
namespace ident {

// `value` with `precision` significant digits ("0.0463", "1.2e+03", "nan").
std::string FormatNumber(double value, int precision = 4);

// "a, b, c".
std::string JoinNames(const std::vector<std::string>& names);

}  // namespace ident
}  // namespace heli
