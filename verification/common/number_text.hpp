// Numbers as text for scene overrides (--set key=value) and record variants.
#pragma once

#include <sstream>
#include <string>

namespace seep::verification {

/// v with `digits` significant digits (17 round-trips a double exactly).
inline std::string number_text(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

} // namespace seep::verification
