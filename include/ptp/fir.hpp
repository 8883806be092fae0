// SPDX-License-Identifier: MIT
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
// set can serve several axes. Fixed point: exact products, rounded once and saturated at the
// end (see fixed.hpp); when the weights' sum of |raw| values proves that a narrower register
// cannot overflow (Q15: sum |w| < 2, int32 sum; Q15.16: int64 without per-product checks),
// set_params selects it: the same result, fewer instructions. Fir<..., FirSum::narrow> takes the
// narrow register always and tests nothing per step; its set_params refuses weights that do not
// prove it exact (docs/fixed_point.md has the bounds).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "params.hpp"
#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of Fir<T, N1, N2> with Taps = N1 + N2. Units: cmd per pos.
template <std::size_t Taps>
struct FirParams {
  std::array<double, Taps> w{};  ///< w_1 ... w_{N1+N2} of eq. 13, cmd per pos

  static constexpr const char* block = "Fir";
  static constexpr auto fields() noexcept {
    return std::tuple{field("w", &FirParams::w, "cmd/pos", "weights w_1 ... w_{N1+N2} (eq. 13)")
                          .at_least(-max_coefficient)
                          .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// The sum register of a fixed-point Fir (floating point has one; there the choice changes nothing).
enum class FirSum : std::uint8_t {
  by_weights,  ///< set_params takes the narrow register when the weights prove it exact, else the
               ///< wide one; one test of that choice per step
  narrow,      ///< the narrow register always, no test per step; set_params refuses weights that do
               ///< not prove it exact (out_of_range, field "w")
};

/// set_params replaces the weights; the FIR itself has no state (the queue holds it).
template <Scalar T, std::size_t N1, std::size_t N2, FirSum Sum = FirSum::by_weights>
class Fir {
  static_assert(N1 >= 1, "ptp::Fir: N1 (past and current samples) must be >= 1");

 public:
  static constexpr std::size_t taps = N1 + N2;
  using Params = FirParams<taps>;

  Fir() = default;
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status)) e = check_representable<T, Params>("w", p.w);
    if (is_error(e.status)) return diag_.reject(e);
    std::array<T, taps> w{};
    for (std::size_t i = 0; i < taps; ++i) w[i] = from_double<T>(p.w[i]);
    const bool narrow = narrow_fits<T>(raw_l1(w));  // fixed point: the int32 (Q15) register is exact
    if constexpr (Sum == FirSum::narrow && scalar_traits<T>::is_fixed)
      if (!narrow) return diag_.reject(field_error<Params>(Status::out_of_range, "w"));
    w_ = w;
    narrow_ = narrow;
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr const ErrorInfo& last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { out_ = T{}; }
  [[nodiscard]] const std::array<T, taps>& coefficients() const noexcept { return w_; }

  /// eq. 13 over a queue holding x_r(k - Past + 1) ... x_r(k + Future).
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::past >= N1 && Q::future >= N2, "ptp::Fir: the look-ahead queue is too short");
    const T* x = q.data() + (Q::past - N1);                            // x_r(k - N1 + 1), contiguous
    out_ = dot<taps>(w_.data(), x, Sum == FirSum::narrow || narrow_);  // eq. 13, unrolled
    return out_;
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(*in.queue);
  }
  /// The output of the last step (for logging a block's share of the command).
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  std::array<T, taps> w_{};
  T out_{};
  bool narrow_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
