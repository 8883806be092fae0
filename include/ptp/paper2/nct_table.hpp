// SPDX-License-Identifier: MIT
// ptp/paper2/nct_table.hpp — the nominal characteristic trajectory (NCT) of paper 2 (Sato & Maeda), as a
// phase-plane lookup: error e -> NCT error rate.
//
// The NCT is the velocity of the mechanism against its remaining distance while it decelerates
// freely (docs/design_notes.md: the deceleration curve, not the acceleration one, and not a straight line).
// Near the origin it is linear with slope -alpha (Sec. 3.2 I). The table stores the magnitude
// f(d) >= 0 at d = i * spacing, i = 0 .. M-1, with f(0) = 0 and f non-decreasing; the lookup is
// odd-symmetric:   rate(e) = -sign(e) f(|e|)   (moving toward the target shrinks |e|).
// Beyond the last point the rate holds f(d_max) (the top speed of the curve).
//
// Lookup: uniform grid, O(1): one multiply by 1/spacing, a floor, one linear interpolation. No
// search, no division, the same cycle count for every error (a binary search over a
// non-uniform grid would cost log2(M) data-dependent branches). design::build_nct resamples a
// measured curve onto the grid.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"

namespace ptp {

/// The curve itself, independent of the scalar type (design::build_nct produces it). Units: pos
/// is the controller's position unit, rates are pos per the velocity's time unit (paper 2: um and
/// um/ms, so alpha is in 1/ms).
template <std::size_t M>
struct NctTableParams {
  double spacing{0.0};           ///< grid step, pos
  std::array<double, M> rate{};  ///< f(i spacing), pos per time unit: f(0) = 0, non-decreasing
  double alpha{0.0};             ///< slope of the linear part near the origin, 1 per time unit

  static constexpr const char* block = "NctTable";

  static constexpr const char* summary =
      "`ptp/paper2/nct_table.hpp`: the nominal characteristic trajectory as a phase-plane lookup, error to "
      "error rate (paper 2).";
  static constexpr const char* reference_args = "<M>";  // docs/blocks.md's table title
  static constexpr const char* reference_note =         // docs/blocks.md, under the table's title
      "`rate` has M elements: `rate[0]` = 0, non-decreasing.";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("spacing", &NctTableParams::spacing, "pos", "grid step of the table")
            .greater_than(0)
            .at_most(max_signal),
        field("rate", &NctTableParams::rate, "pos/t", "NCT speed f(i spacing): f(0) = 0, non-decreasing")
            .at_least(0)
            .at_most(max_signal),
        field("alpha", &NctTableParams::alpha, "1/t", "slope near the origin (alpha = m, eqs. 2-5)")
            .greater_than(0)
            .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    const ErrorInfo e = check_fields(*this);
    if (is_error(e.status)) return e;
    if (rate[0] != 0.0) return field_error<NctTableParams>(Status::invalid_parameter, "rate", 0);
    for (std::size_t i = 1; i < M; ++i)  // must be monotone
      if (rate[i] < rate[i - 1])
        return field_error<NctTableParams>(Status::invalid_parameter, "rate", static_cast<int>(i));
    return e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params replaces the table; it keeps no other state.
template <Scalar T, std::size_t M>
class NctTable {
  static_assert(M >= 2, "ptp::NctTable: at least two points (the origin and one more)");
  static_assert(M <= (std::size_t{1} << 24), "ptp::NctTable: too many points (float indexes them exactly)");

 public:
  using Params = NctTableParams<M>;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T inv_spacing{};           ///< 1 / spacing, per pos
    std::array<T, M + 1> f{};  ///< the speeds, the last repeated
    double alpha{0.0};         ///< the fit's alpha (reported, not used by the step)
  };
  using Coefficients = CoefficientSet<Values>;

  NctTable() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status)) e = check_representable<T, Params>("rate", p.rate);
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 2>{
          {{"spacing", p.spacing * static_cast<double>(M - 1)}, {"spacing", 1.0 / p.spacing}}});
    if (is_error(e.status)) return diag_.reject(e);
    for (std::size_t i = 0; i < M; ++i) f_[i] = from_double<T>(p.rate[i]);
    f_[M] = f_[M - 1];  // the last point's neighbour: the lookup needs no branch for it
    last_ = scalar_traits<T>::from_int(static_cast<std::int32_t>(M - 1));
    inv_spacing_ = from_double<T>(1.0 / p.spacing);
    alpha_ = p.alpha;
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] double alpha() const noexcept { return alpha_; }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    return detail::stamp(Values{inv_spacing_, f_, alpha_}, ready_);
  }
  /// Switch to `c` between two samples, O(M) (a copy; alpha is copied, not computed). The table
  /// has no state. Status::not_ready for a set no configured block produced (nothing changes).
  /// Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "NctTable::adopt");
    inv_spacing_ = c.data().inv_spacing;
    f_ = c.data().f;
    alpha_ = c.data().alpha;
    last_ = scalar_traits<T>::from_int(static_cast<std::int32_t>(M - 1));
    ready_ = true;
    return Status::ok;
  }

  /// f(|e|) >= 0: the NCT speed at distance |e| from the target.
  /// Beyond the table (and for NaN) it is f(d_max).
  [[nodiscard]] T speed(T e) const noexcept {
    T u = abs(e) * inv_spacing_;  // >= 0 or NaN
    if (!(u < last_)) u = last_;  // one compare bounds the index; NaN lands on the last point
    const index_split<T> at = scalar_traits<T>::split_nonneg(u);
    const auto k = static_cast<std::size_t>(at.index);
    // at k = M - 1: f_[M] = f_[M - 1] and frac = 0
    return f_[k] + scalar_traits<T>::mul_fraction(f_[k + 1] - f_[k], at.frac);
  }
  /// The NCT error rate at error e: -sign(e) f(|e|).
  [[nodiscard]] T rate(T e) const noexcept {
    const T f = speed(e);
    return e < T{} ? f : -f;
  }

 private:
  T inv_spacing_{}, last_{};  // last_ = M - 1; before f_: one base address serves the lookup
  std::array<T, M + 1> f_{};  // f_[M] repeats f_[M - 1]
  double alpha_{0.0};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
