// SPDX-License-Identifier: MIT
// ptp/fir_increment.hpp — look-ahead FIR feedforward on reference increments (our form of eq. 13).
//
// FirIncrement<T, N1, N2>:
//   v(k) = sum_{j=-(N1-1)..N2} c_j (x_r(k+j) - x_r(k+j-1))
//   Zero DC gain by construction (a constant reference has zero increments), so eq. 16 is not
//   needed, and the increments are small numbers: the least-squares fit is far better
//   conditioned than on absolute positions. Needs a queue with Past >= N1 + 1.
//   Equivalent to eq. 13 with N1 + 1 past taps w_i = c_i - c_{i+1} (sum w = 0).
//
// Coefficients are kept apart from the state (the queue); fixed point sums in the wide
// accumulator and rounds once at the end (see fixed.hpp).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>

#include "params.hpp"
#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of FirIncrement<T, N1, N2> with Taps = N1 + N2. Units: cmd per pos (of increment).
template <std::size_t Taps>
struct FirIncrementParams {
  std::array<double, Taps> c{};  ///< c_{-(N1-1)} ... c_{N2}, cmd per pos

  static constexpr const char* block = "FirIncrement";
  static constexpr auto fields() noexcept {
    return std::tuple{field("c", &FirIncrementParams::c, "cmd/pos", "coefficients c_{-(N1-1)} ... c_{N2}")
                          .at_least(-max_coefficient)
                          .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params replaces the coefficients; the FIR itself has no state (the queue holds it).
template <Scalar T, std::size_t N1, std::size_t N2>
class FirIncrement {
  static_assert(N1 >= 1, "ptp::FirIncrement: N1 must be >= 1");

 public:
  static constexpr std::size_t taps = N1 + N2;
  using Params = FirIncrementParams<taps>;

  FirIncrement() = default;
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status)) e = check_representable<T, Params>("c", p.c);
    if (is_error(e.status)) return diag_.reject(e);
    for (std::size_t i = 0; i < taps; ++i) c_[i] = from_double<T>(p.c[i]);
    // the same sum on positions: w_0 = -c_0, w_i = c_{i-1} - c_i, w_N = c_{N-1} (sum w = 0), so
    // a step is one dot product over N + 1 samples instead of N differences and a dot product.
    // Fixed point: w is exact in T unless a difference saturates, then the increments are kept.
    bool exact = true;
    for (std::size_t i = 0; i <= taps; ++i) {
      const double wi = (i < taps ? p.c[i] : 0.0) * -1.0 + (i > 0 ? p.c[i - 1] : 0.0);
      w_[i] = from_double<T>(wi);
      if constexpr (scalar_traits<T>::is_fixed)
        exact = exact && w_[i] == (i > 0 ? c_[i - 1] : T{}) - (i < taps ? c_[i] : T{}) &&
                representable<T>(wi, true);
    }
    positions_ = exact;
    narrow_ = narrow_fits<T>(raw_l1(w_));
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr const ErrorInfo& last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { out_ = T{}; }
  [[nodiscard]] const std::array<T, taps>& coefficients() const noexcept { return c_; }

  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::past >= N1 + 1 && Q::future >= N2, "ptp::FirIncrement: queue needs Past >= N1 + 1");
    const T* prev = q.data() + (Q::past - N1 - 1);               // x_r(k - N1): Past >= N1 + 1
    if (!scalar_traits<T>::is_fixed || positions_) [[likely]] {  // floating point: always (no test)
      out_ = dot<taps + 1>(w_.data(), prev, narrow_);
    } else {  // fixed point with weights that T cannot hold exactly: the increments themselves
      const T* x = prev + 1;
      Accumulator<T> acc;
      for (std::size_t i = 0; i < taps; ++i) acc.mac(c_[i], x[i] - prev[i]);
      out_ = acc.value();
    }
    return out_;
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(*in.queue);
  }
  /// The output of the last step (for logging a block's share of the command).
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  std::array<T, taps> c_{};
  std::array<T, taps + 1> w_{};  // the same filter on positions
  T out_{};
  bool positions_{false}, narrow_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
