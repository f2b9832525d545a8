#include "heli/ident/text.h"

#include <sstream>

namespace heli {
namespace ident {

std::string FormatNumber(double value, int precision) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

}  // namespace ident
}  // namespace heli
