// ptp/fir.hpp — look-ahead FIR feedforward of paper 1, eq. 13, on positions (the paper's form).
//
// Fir<T, N1, N2>:
//   v_fir(k) = sum_{i=1..N1+N2} w_i x_r(k - N1 + i)                                  (eq. 13)
//   N1 past-and-current samples, N2 future ones; read from a LookaheadQueue<T, >=N1, >=N2>.
//   A non-zero sum(w) gives v = x sum(w) at rest: remove it with eq. 16 (design/fir_fit.hpp).
//
// The form on reference increments is FirIncrement (fir_increment.hpp).
//
// Coefficients are kept apart from the state (the queue), as CMSIS-DSP does: one coefficient
// set can serve several axes. Fixed point: the sum runs in the wide accumulator (exact
// products), rounded once and saturated at the end (see fixed.hpp).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>

#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

namespace detail {
template <Scalar T, std::size_t N>
Status load_coefficients(const std::array<double, N>& in, std::array<T, N>& out) noexcept {
  const double hi = to_double(scalar_traits<T>::max()), lo = to_double(scalar_traits<T>::lowest());
  for (double c : in) {
    if (!std::isfinite(c)) return Status::not_finite;
    if (c > hi || c < lo || std::fabs(c) > max_coefficient) return Status::out_of_range;
  }
  for (std::size_t i = 0; i < N; ++i) out[i] = from_double<T>(in[i]);
  return Status::ok;
}
}  // namespace detail

template <Scalar T, std::size_t N1, std::size_t N2>
class Fir {
  static_assert(N1 >= 1, "ptp::Fir: N1 (past and current samples) must be >= 1");

 public:
  static constexpr std::size_t taps = N1 + N2;
  struct Params {
    std::array<double, N1 + N2> w{};  ///< w_1 ... w_{N1+N2} of eq. 13
    [[nodiscard]] Status validate() const noexcept {
      for (double c : w)
        if (!std::isfinite(c)) return Status::not_finite;
      return Status::ok;
    }
  };

  Fir() = default;
  explicit Fir(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    std::array<T, taps> w{};
    const Status s = detail::load_coefficients<T, taps>(p.w, w);
    if (is_error(s)) return report(s, "Fir::set_params");
    w_ = w;
    return s;
  }
  void reset() noexcept {}
  [[nodiscard]] const std::array<T, taps>& coefficients() const noexcept { return w_; }

  /// eq. 13 over a queue holding x_r(k - Past + 1) ... x_r(k + Future).
  template <class Q>
  [[nodiscard]] T step(const Q& q) const noexcept {
    static_assert(Q::past >= N1 && Q::future >= N2, "ptp::Fir: the look-ahead queue is too short");
    const T* x = q.data() + (Q::past - N1);  // x_r(k - N1 + 1), contiguous
    Accumulator<T> acc;
#pragma GCC unroll 64  // taps is a compile-time constant: straight-line MACs, no loop overhead
    for (std::size_t i = 0; i < taps; ++i) acc.mac(w_[i], x[i]);
    return acc.value();
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) const noexcept {
    return step(*in.queue);
  }

 private:
  std::array<T, taps> w_{};
};

}  // namespace ptp
