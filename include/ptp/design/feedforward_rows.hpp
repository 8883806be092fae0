// SPDX-License-Identifier: MIT
// ptp/design/feedforward_rows.hpp — the regressor rows of our feedforward's least-squares fit, one
// row per sample of a learned cycle: FirIncrement's increments of the reference x_r(k + j) -
// x_r(k + j - 1), j = -(n1 - 1) ... n2, then (optional) OnePoleTail's state and FrictionFeedforward's
// s - l. The tail and friction columns come from the blocks' own arithmetic (in double), so the fit
// and the loop agree. ptp_paper1 and ptp_tune ff both fit with these rows.
//
// Thread level: design math in double. Allocation-free: the reference and the storage of the tail
// and friction columns are the caller's (they must outlive the rows), so a cycle has any length.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <algorithm>
#include <cstddef>
#include <span>

#include "../core/status.hpp"
#include "../paper1/friction_feedforward.hpp"
#include "../paper1/one_pole_tail.hpp"

namespace ptp::design {

/// The columns of a row: the FIR's window and which of the extra terms are fitted with it.
struct FeedforwardColumns {
  std::size_t n1{10}, n2{8};     ///< FirIncrement<T, n1, n2>'s window
  bool tail{false};              ///< OnePoleTail's column
  double tail_pole{0.0};         ///< its pole (also FrictionFeedforward's)
  bool friction{false};          ///< FrictionFeedforward's column
  double friction_band{1.0};     ///< its rate_band, the reference's unit per sample
  std::size_t friction_lead{1};  ///< its Lead: the increment it sees, samples ahead
  static constexpr std::size_t max_taps = 64;
};

class FeedforwardRows {
 public:
  /// The values of `work` the rows of a cycle of n samples need: n per extra column.
  [[nodiscard]] static constexpr std::size_t work_size(std::size_t n, const FeedforwardColumns& c) noexcept {
    return n * ((c.tail ? 1u : 0u) + (c.friction ? 1u : 0u));
  }
  /// The rows of the cycle `xr` (the reference, one value per sample), the extra columns kept in
  /// `work` (at least work_size values). invalid_parameter for an empty window or more than max_taps
  /// taps, or a pole or band the blocks refuse; out_of_range for an empty cycle or too small a work.
  /// Nothing is formed then. Thread level (the regressors run the blocks in double).
  /// A template only so that its double blocks are instantiated where it is called, not where the
  /// header is included: ptp/ptp.hpp compiles on a core without a double FPU (M0+, M3, M4F, M33),
  /// where calling this needs PTP_ALLOW_SOFT_DOUBLE (scalar.hpp).
  template <class Real = double>
  Status set(std::span<const double> xr, const FeedforwardColumns& c, std::span<double> work) noexcept {
    ready_ = false;
    if (c.n1 == 0 || c.n1 + c.n2 > FeedforwardColumns::max_taps) return Status::invalid_parameter;
    if (xr.empty() || work.size() < work_size(xr.size(), c)) return Status::out_of_range;
    xr_ = xr;
    c_ = c;
    tail_ = work.first(c.tail ? xr.size() : 0);
    friction_ = work.subspan(tail_.size(), c.friction ? xr.size() : 0);
    if (c.tail) {
      OnePoleTail<Real> t;
      if (is_error(t.set_params({.pole = c.tail_pole, .gain = 1.0}))) return Status::invalid_parameter;
      for (std::size_t k = 0; k < xr.size(); ++k)
        tail_[k] = t.step_increment(k > 0 ? xr[k] - xr[k - 1] : 0.0);
    }
    if (c.friction) {
      FrictionFeedforward<Real, 1> f;
      if (is_error(f.set_params({.pole = c.tail_pole, .gain = 1.0, .rate_band = c.friction_band})))
        return Status::invalid_parameter;
      const auto lead = static_cast<long>(c.friction_lead);
      for (long k = 0; k < static_cast<long>(xr.size()); ++k)
        friction_[static_cast<std::size_t>(k)] = f.step_increment(at(k + lead) - at(k + lead - 1));
    }
    ready_ = true;
    return Status::ok;
  }
  [[nodiscard]] bool ready() const noexcept { return ready_; }
  /// The columns of a row.
  [[nodiscard]] std::size_t columns() const noexcept {
    return c_.n1 + c_.n2 + (c_.tail ? 1u : 0u) + (c_.friction ? 1u : 0u);
  }
  /// The reference at sample k, held at its ends (before the cycle: its first value; after: its last).
  [[nodiscard]] double at(long k) const noexcept {
    return xr_[static_cast<std::size_t>(std::clamp(k, 0L, static_cast<long>(xr_.size()) - 1))];
  }
  /// Sample k's row into out[0 .. columns()); out must be at least that long (nothing is written
  /// otherwise, or before set() succeeded, or for k outside the cycle).
  void row(long k, std::span<double> out) const noexcept {
    if (!ready_ || out.size() < columns() || k < 0 || k >= static_cast<long>(xr_.size())) return;
    std::size_t i = 0;
    for (; i < c_.n1 + c_.n2; ++i) {
      const long j = k - static_cast<long>(c_.n1) + 1 + static_cast<long>(i);
      out[i] = at(j) - at(j - 1);
    }
    if (c_.tail) out[i++] = tail_[static_cast<std::size_t>(k)];
    if (c_.friction) out[i] = friction_[static_cast<std::size_t>(k)];
  }

 private:
  std::span<const double> xr_{};
  FeedforwardColumns c_{};
  std::span<double> tail_{}, friction_{};
  bool ready_{false};
};

}  // namespace ptp::design
