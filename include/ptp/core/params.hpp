// SPDX-License-Identifier: MIT
// ptp/core/params.hpp — one field list per parameter struct: validation, diagnostics and docs.
//
// Every block's parameter struct (PControlParams, SlidingModeParams, ...) is a plain aggregate
// of doubles, integers, bools and std::arrays of double, independent of the scalar type. Next to
// its fields it lists them once:
//
//   static constexpr const char* block = "PControl";
//   static constexpr auto fields() noexcept {
//     return std::tuple{field("kp", &PControlParams::kp, "cmd/pos", "position gain Kp").greater_than(0)
//                           .at_most(max_coefficient), ...};
//   }
//
// From that one list follow: range and finiteness checks with an ErrorInfo that names the block,
// the field and the array element (check_fields); the demos' `--set block.field=value` keys; and
// the parameter reference in docs/blocks.md (tools/ptp_params prints it). The default shown there
// is the value of a default-constructed struct, so docs, validation and code cannot drift.
// Optional, for that reference only: `reference_note` (a line under the table's title) and
// `reference_args` (a template struct's parameters in the title, "<Taps>"). ptp.hpp's
// `ptp::AllParams` lists the structs in the reference's order.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <tuple>
#include <type_traits>

#include "../detail/cx_math.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// A list of types (ptp.hpp's `AllParams`: every block's parameter struct).
template <class... P>
struct TypeList {};

/// One field of a parameter struct P: its name, the member, its unit, its valid range.
/// Floating fields must be finite and inside the range; integer fields inside the range (an
/// enumeration as its underlying integer, its values listed in `what`); bools are not
/// range-checked. For std::array<double, N> fields every element is checked.
template <class P, class M>
struct Field {
  const char* name{nullptr};
  M P::*member{nullptr};
  const char* unit{nullptr};  ///< "" for dimensionless
  const char* what{nullptr};  ///< one line for the docs
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{false};
  bool hi_open{false};

  [[nodiscard]] constexpr Field greater_than(double v) const noexcept { return with_lo(v, true); }
  [[nodiscard]] constexpr Field at_least(double v) const noexcept { return with_lo(v, false); }
  [[nodiscard]] constexpr Field less_than(double v) const noexcept { return with_hi(v, true); }
  [[nodiscard]] constexpr Field at_most(double v) const noexcept { return with_hi(v, false); }

  /// true when v lies in the valid range (NaN never does).
  [[nodiscard]] constexpr bool in_range(double v) const noexcept {
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }

 private:
  [[nodiscard]] constexpr Field with_lo(double v, bool open) const noexcept {
    Field f = *this;
    f.lo = v;
    f.lo_open = open;
    return f;
  }
  [[nodiscard]] constexpr Field with_hi(double v, bool open) const noexcept {
    Field f = *this;
    f.hi = v;
    f.hi_open = open;
    return f;
  }
};

template <class P, class M>
[[nodiscard]] constexpr Field<P, M> field(const char* name, M P::*member, const char* unit,
                                          const char* what) noexcept {
  return Field<P, M>{name, member, unit, what};
}

namespace detail {
template <class M>
struct is_std_array : std::false_type {};
template <class E, std::size_t N>
struct is_std_array<std::array<E, N>> : std::true_type {};

/// A field's value as the double its range is checked in (an enumeration: its underlying integer).
template <class M>
[[nodiscard]] constexpr double field_value(const M& v) noexcept {
  if constexpr (std::is_enum_v<M>)
    return static_cast<double>(static_cast<std::underlying_type_t<M>>(v));
  else
    return static_cast<double>(v);
}

template <class P, class M>
constexpr bool check_field(const P& p, const Field<P, M>& f, ErrorInfo& e) noexcept {
  const M& v = p.*(f.member);
  if constexpr (std::is_same_v<M, bool>) {
    return true;
  } else if constexpr (is_std_array<M>::value) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double x = static_cast<double>(v[i]);
      if (!cx::isfinite(x) || !f.in_range(x)) {
        e = ErrorInfo{cx::isfinite(x) ? Status::invalid_parameter : Status::not_finite, P::block, f.name,
                      static_cast<int>(i)};
        return false;
      }
    }
    return true;
  } else {
    const double x = field_value(v);
    if constexpr (std::is_floating_point_v<M>) {
      if (!cx::isfinite(x)) {
        e = ErrorInfo{Status::not_finite, P::block, f.name, -1};
        return false;
      }
    }
    if (!f.in_range(x)) {
      e = ErrorInfo{Status::invalid_parameter, P::block, f.name, -1};
      return false;
    }
    return true;
  }
}

/// P's field list as a constant: the checks read their ranges from it, folded into the code,
/// instead of building the list at run time on each set_params (its strings then stay out of the
/// image but for the names an error reports).
template <class P>
inline constexpr auto field_list = P::fields();
}  // namespace detail

/// Check every field of p against its list; the first failure names its block, field and element.
template <class P>
[[nodiscard]] constexpr ErrorInfo check_fields(const P& p) noexcept {
  ErrorInfo e{Status::ok, P::block, "", -1};
  std::apply([&](const auto&... f) { (void)(detail::check_field(p, f, e) && ...); }, detail::field_list<P>);
  return e;
}

/// An error about one field of P (for the checks that involve more than one field).
template <class P>
[[nodiscard]] constexpr ErrorInfo field_error(Status s, const char* field_name, int index = -1) noexcept {
  return ErrorInfo{s, P::block, field_name, index};
}

/// true when v converts to T without leaving T's range and, for v != 0, without rounding to 0:
/// a parameter that the scalar type cannot hold is out_of_range, never silently saturated.
/// (`may_vanish`: for a threshold, rounding a tiny value to 0 is harmless and allowed.)
template <Scalar T>
[[nodiscard]] constexpr bool representable(double v, bool may_vanish = false) noexcept {
  if constexpr (scalar_traits<T>::is_fixed) {
    if (!(cx::fabs(v) <= to_double(scalar_traits<T>::max()))) return false;
    return may_vanish || v == 0.0 || to_double(from_double<T>(v)) != 0.0;
  } else {
    (void)may_vanish;
    return cx::fabs(v) <= static_cast<double>(std::numeric_limits<T>::max());
  }
}

/// Convert the fields a block stores in T: the first one T cannot hold gives out_of_range,
/// naming the field. `checks` are {name, value} pairs.
struct Converted {
  const char* name{nullptr};
  double value{0.0};
  bool may_vanish{false};  ///< a threshold: rounding a tiny value to 0 is allowed
};
template <Scalar T, class P, std::size_t N>
[[nodiscard]] constexpr ErrorInfo check_representable(const std::array<Converted, N>& values) noexcept {
  for (const Converted& c : values)
    if (!representable<T>(c.value, c.may_vanish)) return field_error<P>(Status::out_of_range, c.name);
  return ErrorInfo{Status::ok, P::block, "", -1};
}
/// The same for every element of an array field.
template <Scalar T, class P, std::size_t N>
[[nodiscard]] constexpr ErrorInfo check_representable(const char* name,
                                                      const std::array<double, N>& v) noexcept {
  for (std::size_t i = 0; i < N; ++i)
    if (!representable<T>(v[i])) return field_error<P>(Status::out_of_range, name, static_cast<int>(i));
  return ErrorInfo{Status::ok, P::block, "", -1};
}

/// The diagnostic state every block keeps: the last rejected parameter (status ok when none).
/// All zero while there is none, so a constinit block's diagnostics add nothing to the flash
/// image (its state can sit in .bss; ErrorInfo's own defaults are "" and -1).
class ParamDiagnostics {
 public:
  /// Record a rejection, forward it to the error hook and return its status.
  constexpr Status reject(const ErrorInfo& e) noexcept {
    status_ = e.status;
    where_ = e.where;
    field_ = e.field;
    index_plus_1_ = e.index + 1;
    return report(e);
  }
  constexpr void accept() noexcept { *this = ParamDiagnostics{}; }
  /// The last rejected parameter: block, field, element and status (status ok: none since the
  /// last accepted set).
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept {
    return ErrorInfo{status_, where_ != nullptr ? where_ : "", field_ != nullptr ? field_ : "",
                     index_plus_1_ - 1};
  }

 private:
  Status status_{Status::ok};
  const char* where_{nullptr};
  const char* field_{nullptr};
  int index_plus_1_{0};
};

}  // namespace ptp
