// SPDX-License-Identifier: MIT
// Markdown tables from parameter structs' field lists (ptp/core/params.hpp): one row per field with its
// unit, valid range, default and meaning. ptp_params prints the blocks' and the plants' references
// with them, and the demos (`--keys`) their own settings, so no table restates a range by hand.
#pragma once

#include <ptp/core/params.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>

namespace host {

inline std::string table_num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string s;  // 1e+06 -> 1e6
  for (const char* c = buf; *c != '\0'; ++c) {
    if (*c == '+' || (*c == '0' && c > buf && (c[-1] == '+' || c[-1] == 'e' || c[-1] == '-') &&
                      c[-1] != '.' && std::string(buf).find('e') < static_cast<std::size_t>(c - buf)))
      continue;
    s += *c;
  }
  return s;
}

inline std::string cell(const char* text) {  // a '|' would end the Markdown table cell
  std::string s;
  for (const char* c = text; *c != '\0'; ++c) s += *c == '|' ? std::string("\\|") : std::string(1, *c);
  return s;
}

template <class M>
struct field_elem {
  using type = M;
};
template <class E, std::size_t N>
struct field_elem<std::array<E, N>> {
  using type = E;
};

template <class P, class M>
inline std::string range(const ptp::Field<P, M>& f) {
  using V = typename field_elem<M>::type;
  if constexpr (std::is_same_v<V, bool>) {
    return "true / false";
  } else {
    double lo = f.lo, hi = f.hi;
    if constexpr (std::is_integral_v<V>) {  // an integer field's own type bounds it
      lo = std::max(lo, static_cast<double>(std::numeric_limits<V>::min()));
      hi = std::min(hi, static_cast<double>(std::numeric_limits<V>::max()));
    }
    return std::string(f.lo_open ? "(" : "[") + table_num(lo) + ", " + table_num(hi) +
           (f.hi_open ? ")" : "]");
  }
}

template <class P, class M>
inline std::string default_of(const ptp::Field<P, M>& f) {
  const P defaults{};
  const M& v = defaults.*(f.member);
  if constexpr (std::is_same_v<M, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_enum_v<M>) {
    return table_num(ptp::detail::field_value(v));
  } else if constexpr (std::is_arithmetic_v<M>) {
    return table_num(static_cast<double>(v));
  } else {
    bool same = true;
    for (auto x : v) same = same && x == v[0];
    return same ? table_num(static_cast<double>(v[0])) + " (each)" : "(per element)";
  }
}

/// The rows of P's fields under a `heading` column: `prefix.name` (the name alone for an empty
/// prefix), unit, range, default (of a default-constructed P) and meaning.
template <class P>
void field_rows(std::ostringstream& out, const std::string& prefix = "", const char* heading = "key") {
  out << "| " << heading << " | unit | valid | default | meaning |\n| --- | --- | --- | --- | --- |\n";
  const auto row = [&](const auto& f) {
    out << "| `" << (prefix.empty() ? "" : prefix + ".") << f.name << "` | "
        << (f.unit[0] != '\0' ? f.unit : "—") << " | " << range(f) << " | " << default_of(f) << " | "
        << cell(f.what) << " |\n";
  };
  std::apply([&](const auto&... f) { (row(f), ...); }, P::fields());
}

/// One struct's table: its title (`block` + "Params" + `reference_args`), its `summary` (its header
/// and what it is), its `reference_note`, and a row per field of its field list.
template <class P>
void table(std::ostringstream& out) {
  out << "### `" << P::block << "Params";
  if constexpr (requires { P::reference_args; }) out << P::reference_args;
  out << "`\n\n";
  if constexpr (requires { P::summary; }) out << P::summary << "\n\n";
  if constexpr (requires { P::reference_note; }) out << P::reference_note << "\n\n";
  field_rows<P>(out, "", "field");
  out << "\n";
}

}  // namespace host
