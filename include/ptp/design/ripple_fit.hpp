// SPDX-License-Identifier: MIT
// ptp/design/ripple_fit.hpp — RippleFeedforward's tables from cycles learned at several places
// of the travel.
//
// A feedforward fitted at one place (the FIR to the ILC's signal there) already carries the
// thrust of that place. Learn the same move at other places, and what it misses there, the
// residual v^(k) - v_ff(k), is the ripple's share:
//   residual(k) = g_a(x) d2(k) + g_v(x) d1(k),   x = x_r(k + Lead)
//   g(x) = s sin(2 pi (x - origin) / p) + c cos(2 pi (x - origin) / p) + b   (first harmonic)
// with d1, d2 the reference's difference and second difference at k + Lead, as the block takes
// them. Six unknowns, streamed into a LeastSquares; solve() samples both harmonics into the
// block's M points. The constant b corrects the fit's place to the average over the travel.
// Add rows of the place the feedforward was fitted at too: there the residual is small, and it
// pins g there. Work in double: a design step, allocation-free.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "../core/status.hpp"
#include "../paper1/ripple_feedforward.hpp"
#include "fir_fit.hpp"

namespace ptp::design {

template <std::size_t M>
class RippleFit {
 public:
  /// The ripple's pitch and the table's origin, in sensor counts (as the block takes them).
  explicit constexpr RippleFit(double pitch_counts, double origin_counts = 0.0) noexcept
      : pitch_(pitch_counts), origin_(origin_counts) {}

  /// One sample: x = x_r(k + Lead) in counts, d1 and d2 the reference's difference and second
  /// difference there in the loop's position unit, residual what the feedforward missed at k.
  Status add(double x, double d1, double d2, double residual) noexcept {
    if (!valid()) return Status::invalid_parameter;
    const double th = phase(x);  // a non-finite x makes the row non-finite: LeastSquares refuses it
    const double s = std::sin(th), c = std::cos(th);
    return ls_.add({s * d2, c * d2, d2, s * d1, c * d1, d1}, residual);
  }
  [[nodiscard]] std::size_t rows() const noexcept { return ls_.rows(); }

  /// The fit sampled into the block's tables; `out` is untouched unless the status is ok.
  Status solve(RippleFeedforwardParams<M>& out, double ridge = 1e-9) const noexcept {
    if (!valid()) return Status::invalid_parameter;
    std::array<double, 6> w{};
    const Status st = ls_.solve(w, ridge);
    if (is_error(st)) return st;
    const Status v = table(w, out);
    return is_error(v) ? v : st;
  }

  /// For a fit of the ripple together with another feedforward (ptp_tune ff fits it with the
  /// FIR): the row's harmonic columns {sin d2, cos d2, sin d1, cos d1} at x. The constants d2
  /// and d1 are left to the other feedforward when it spans them (a FIR on increments with two
  /// future samples does), or the joint system is singular.
  [[nodiscard]] std::array<double, 4> harmonic_row(double x, double d1, double d2) const noexcept {
    const double th = phase(x);
    const double sn = std::sin(th), cs = std::cos(th);
    return {sn * d2, cs * d2, sn * d1, cs * d1};
  }
  /// The tables from the six weights {s, c, b} of g_a then of g_v (in add()'s column order);
  /// `out` is untouched unless the status is ok.
  Status table(const std::array<double, 6>& w, RippleFeedforwardParams<M>& out) const noexcept {
    if (!valid()) return Status::invalid_parameter;
    RippleFeedforwardParams<M> p;
    p.pitch_counts = pitch_;
    p.origin_counts = origin_;
    for (std::size_t i = 0; i < M; ++i) {
      const double th = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(M);
      p.accel_gain[i] = w[0] * std::sin(th) + w[1] * std::cos(th) + w[2];
      p.rate_gain[i] = w[3] * std::sin(th) + w[4] * std::cos(th) + w[5];
    }
    const Status v = p.validate();
    if (is_error(v)) return v;
    out = p;
    return Status::ok;
  }
  /// Half the peak-to-peak of a table (g_a when `accel`, else g_v): how much the gain varies.
  [[nodiscard]] static double amplitude(const RippleFeedforwardParams<M>& p, bool accel) noexcept {
    const auto& g = accel ? p.accel_gain : p.rate_gain;
    const auto [lo, hi] = std::minmax_element(g.begin(), g.end());
    return 0.5 * (*hi - *lo);
  }

 private:
  static constexpr double kPi = 3.141592653589793;
  [[nodiscard]] bool valid() const noexcept {
    return pitch_ > 0.0 && std::isfinite(pitch_) && std::isfinite(origin_);
  }
  [[nodiscard]] double phase(double x) const noexcept { return 2.0 * kPi * (x - origin_) / pitch_; }

  LeastSquares<6> ls_{};
  double pitch_, origin_;
};

}  // namespace ptp::design
