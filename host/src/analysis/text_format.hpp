// Number formatting shared by the analyses' tables, reports and scripts (internal).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace tendril::host::analysis::text {

// Fixed-point with `decimals` digits; never "-0.000".
inline std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

// `digits` significant digits, compact ("0.1783", "1.5e-07").
inline std::string sig(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v == 0.0 ? 0.0 : v);
  return buf;
}

// "v ± u" with u to two significant digits and v to the same decimal place.
inline std::string plus_minus(double v, double u) {
  int decimals = 6;
  if (u > 0 && std::isfinite(u)) decimals = 1 - static_cast<int>(std::floor(std::log10(u)));
  decimals = decimals < 0 ? 0 : (decimals > 9 ? 9 : decimals);
  return fixed(v, decimals) + " ± " + fixed(u, decimals);
}

// An integer count with thin grouping: 20000 -> "20 000".
inline std::string count(unsigned long long n) {
  std::string d = std::to_string(n), out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i > 0 && (d.size() - i) % 3 == 0) out += ' ';
    out += d[i];
  }
  return out;
}

}  // namespace tendril::host::analysis::text
