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

#include "fir.hpp"  // detail::load_coefficients
#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

template <Scalar T, std::size_t N1, std::size_t N2>
class FirIncrement {
  static_assert(N1 >= 1, "ptp::FirIncrement: N1 must be >= 1");

 public:
  static constexpr std::size_t taps = N1 + N2;
  struct Params {
    std::array<double, N1 + N2> c{};  ///< c_{-(N1-1)} ... c_{N2}
    [[nodiscard]] Status validate() const noexcept {
      for (double v : c)
        if (!std::isfinite(v)) return Status::not_finite;
      return Status::ok;
    }
  };

  FirIncrement() = default;
  explicit FirIncrement(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    std::array<T, taps> c{};
    const Status s = detail::load_coefficients<T, taps>(p.c, c);
    if (is_error(s)) return report(s, "FirIncrement::set_params");
    c_ = c;
    return s;
  }
  void reset() noexcept {}
  [[nodiscard]] const std::array<T, taps>& coefficients() const noexcept { return c_; }

  template <class Q>
  [[nodiscard]] T step(const Q& q) const noexcept {
    static_assert(Q::past >= N1 + 1 && Q::future >= N2, "ptp::FirIncrement: queue needs Past >= N1 + 1");
    const T* prev = q.data() + (Q::past - N1 - 1);  // x_r(k - N1): Past >= N1 + 1
    const T* x = prev + 1;                            // x_r(k - N1 + 1)
    Accumulator<T> acc;
#pragma GCC unroll 64
    for (std::size_t i = 0; i < taps; ++i) acc.mac(c_[i], x[i] - prev[i]);
    return acc.value();
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) const noexcept {
    return step(*in.queue);
  }

 private:
  std::array<T, taps> c_{};
};

}  // namespace ptp
