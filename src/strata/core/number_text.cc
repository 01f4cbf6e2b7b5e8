#include "strata/core/number_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace strata {

int decimals_of(double step, int max_decimals) {
  if (!std::isfinite(step) || step == 0.0) return 0;
  double scaled = std::abs(step);
  for (int d = 0; d < max_decimals; ++d, scaled *= 10.0) {
    // A relative tolerance: 0.05 * 100 is 5.000000000000001.
    if (std::abs(scaled - std::round(scaled)) <= 1e-9 * std::max(1.0, scaled)) return d;
  }
  return max_decimals;
}

std::string format_measured(double value, double step) {
  if (!std::isfinite(value)) return value > 0 ? "inf" : (value < 0 ? "-inf" : "nan");
  char buf[64];
  // Sizes no map has are shown in short scientific form, not 300 digits.
  if (std::abs(value) >= 1e15) {
    std::snprintf(buf, sizeof buf, "%.6g", value);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.*f", decimals_of(step), value);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

double round_measured(double value, double step) {
  if (!std::isfinite(value) || std::abs(value) >= 1e15) return value;
  const double scale = std::pow(10.0, decimals_of(step));
  return std::round(value * scale) / scale;
}

}  // namespace strata
