// Numbers as identification writes them into messages and reports (name lists:
// heli/text.h).
#pragma once

#include <string>
#include <vector>

#include "heli/text.h"

namespace heli {
namespace ident {

// `value` with `precision` significant digits ("0.0463", "1.2e+03", "nan").
std::string FormatNumber(double value, int precision = 4);

}  // namespace ident
}  // namespace heli
