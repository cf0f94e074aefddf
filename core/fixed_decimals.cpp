#include "core/fixed_decimals.h"

#include <cmath>
#include <sstream>

namespace zsm {

std::string fixed_decimals(double value, int digits) {
  if (std::isnan(value)) return "";
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << value;
  return s.str();
}

}  // namespace zsm
