// SPDX-License-Identifier: MIT
// The shared parts of ptp_tune's subcommands (command.hpp): option reading with its checks.
#include "command.hpp"

#include <ptp/core/scalar.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tune {

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string fmt_g(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

double Options::num(const char* k, double def, bool required) const {
  const auto it = v_.find(k);
  if (it == v_.end()) {
    if (required) throw Stop{2, std::string("--") + k + " is required"};
    return def;
  }
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v))
    throw Stop{2, std::string("--") + k + " needs a number, got '" + it->second + "'"};
  return v;
}

double Options::ranged(const char* k, double def, double lo, double hi, bool whole, bool required) const {
  const double v = num(k, def, required);
  if (!has(k)) return v;
  if (!(v >= lo && v <= hi) || (whole && v != std::floor(v))) {
    char b[160];
    std::snprintf(b, sizeof b, ": must be %s in [%g, %g]", whole ? "a whole number" : "a number", lo, hi);
    throw Stop{2, std::string("--") + k + " " + v_.at(k) + b};
  }
  return v;
}

long Options::whole(const char* k, long def, long lo, long hi) const {
  return static_cast<long>(
      ranged(k, static_cast<double>(def), static_cast<double>(lo), static_cast<double>(hi), true));
}

Stop untrusted(const char* what, const ptp::ErrorInfo& e) {
  std::string m = std::string(what) + ": " + e.where + "." + e.field;
  if (e.index >= 0) {
    m += '[';
    m += std::to_string(e.index);
    m += ']';
  }
  return Stop{3, m + " is " + ptp::to_string(e.status) + ": nothing written"};
}

Stop untrusted_value(const char* what, double a, double b) {
  char s[200];
  std::snprintf(s, sizeof s, " %g, %g: beyond what a block accepts (|v| <= %g): nothing written", a, b,
                ptp::max_coefficient);
  return Stop{3, what + std::string(s)};
}

}  // namespace tune
