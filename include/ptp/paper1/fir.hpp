// SPDX-License-Identifier: MIT
// ptp/paper1/fir.hpp — look-ahead FIR feedforward of paper 1, eq. 13, on positions (the paper's form).
//
// Fir<T, N1, N2>:
//   v_fir(k) = sum_{i=1..N1+N2} w_i x_r(k - N1 + i)                                  (eq. 13)
//   N1 past-and-current samples, N2 future ones; read from a LookaheadQueue<T, >=N1, >=N2>.
//
// The window relative to the current reference. With eq. 16's sum w = 0, eq. 13 does not change
// when the whole reference shifts: v = sum_i w_i (x_r(k - N1 + i) - x_r(k)). That is what the
// block evaluates, on the queue's increments (formed exactly in integers), as
//   v = sum_m c_m d(k - N1 + 1 + m),  m = 1 .. N1 + N2 - 1,
//   c_m = sum_{i > m} w_i (= -sum_{i <= m} w_i when sum w = 0),
// one tap fewer than eq. 13 and independent of where the axis is. A FIR without eq. 16 (sum w !=
// 0) would command x_r(k) sum w at rest, a constant that depends on the place of the travel and
// that the paper itself removes (Remark 9); here that term is dropped: the block runs eq. 13
// with the current tap's weight w_{N1} replaced by w_{N1} - sum w, and set_params says so
// (Status::warn_dc_removed). Apply eq. 16 (design/fir_fit.hpp) to choose how the sum is removed.
//
// The form on reference increments with its own coefficients is FirIncrement (fir_increment.hpp).
//
// Coefficients are kept apart from the state (the queue), as CMSIS-DSP does: one coefficient
// set can serve several axes. Fixed point: exact products, rounded once and saturated at the
// end (see fixed.hpp); when the coefficients' sum of |raw| values proves that a narrower register
// cannot overflow (Q15: sum |c| < 2, int32 sum; Q15.16: int64 without per-product checks),
// set_params selects it: the same result, fewer instructions. Fir<..., FirSum::narrow> takes the
// narrow register always and tests nothing per step; its set_params refuses weights that do not
// prove it exact (docs/fixed_point.md has the bounds).
//
// Interrupt: step(), reset(), the accessors. set_params: thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "../core/coefficients.hpp"
#include "../core/dot.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of Fir<T, N1, N2> with Taps = N1 + N2. Units: cmd per pos.
template <std::size_t Taps>
struct FirParams {
  std::array<double, Taps> w{};  ///< w_1 ... w_{N1+N2} of eq. 13, cmd per pos

  static constexpr const char* block = "Fir";

  static constexpr const char* summary =
      "`ptp/paper1/fir.hpp`: look-ahead FIR feedforward on positions, the paper's form (paper 1, eq. 13).";
  static constexpr const char* reference_args = "<Taps>";  // docs/blocks.md's table title
  static constexpr const char* reference_note =            // docs/blocks.md, under the table's title
      "`Taps` = N1 + N2 of `Fir<T, N1, N2>`.";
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
  /// What set_params computes (coefficients.hpp).
  struct Values {
    std::array<T, (taps > 1 ? taps - 1 : 1)> c{};  ///< c_1 ... c_{N1+N2-1} on the increments
    bool narrow{false};                            ///< fixed point: the int32 (Q15) register is exact
  };
  using Coefficients = CoefficientSet<Values>;

  Fir() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_error(e.status)) return diag_.reject(e);
    // c_m = sum_{i > m} w_i over the increments (see above); the DC term sum w is dropped
    std::array<double, (inc_taps > 0 ? inc_taps : 1)> c{};
    double sum = 0.0, l1 = 0.0;
    for (std::size_t i = 0; i < taps; ++i) sum += p.w[i], l1 += cx::fabs(p.w[i]);
    double tail = 0.0;
    for (std::size_t m = inc_taps; m-- > 0;) {
      tail += p.w[m + 1];
      c[m] = m + 1 >= N1 ? tail : tail - sum;  // the past side: -sum_{i <= m} w_i
    }
    std::array<T, (inc_taps > 0 ? inc_taps : 1)> ct{};
    for (std::size_t m = 0; m < inc_taps; ++m) {
      if (!representable<T>(c[m]))  // index: the increment tap m whose coefficient T cannot hold
        return diag_.reject(field_error<Params>(Status::out_of_range, "w", static_cast<int>(m)));
      ct[m] = from_double<T>(c[m]);
    }
    const bool narrow = narrow_fits<T>(raw_l1(ct));  // fixed point: the int32 (Q15) register is exact
    if constexpr (Sum == FirSum::narrow && scalar_traits<T>::is_fixed)
      if (!narrow) return diag_.reject(field_error<Params>(Status::out_of_range, "w"));
    k_.c = ct;
    k_.narrow = narrow;
    ready_ = true;
    diag_.accept();
    // sum w beyond the rounding of eq. 16: the output at rest would have depended on the place
    return cx::fabs(sum) > 1e-9 * l1 ? Status::warn_dc_removed : e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { out_ = T{}; }
  /// What the step multiplies: c_1 ... c_{N1+N2-1} on the increments d(k - N1 + 2) ... d(k + N2).
  [[nodiscard]] constexpr const std::array<T, (taps > 1 ? taps - 1 : 1)>& increment_weights() const noexcept {
    return k_.c;
  }
  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(taps). The block has no state (its window is the
  /// queue's), so the next output is the new FIR's: not bumpless, by the change of the weights
  /// times the window's increments (zero at rest: eq. 16 keeps the output at rest zero for both).
  /// Status::not_ready for a set no configured block produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "Fir::adopt");
  }

  /// eq. 13 on the window relative to x_r(k), over the queue's increments. Interrupt.
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::past >= N1, "ptp::Fir: the queue needs Past >= N1 (x_r(k - N1 + 1))");
    static_assert(Q::future >= N2, "ptp::Fir: the queue needs Future >= N2 (x_r(k + N2))");
    if constexpr (inc_taps == 0) {
      out_ = T{};  // one tap: all of it is the DC term
    } else {
      const T* d = q.increments() + (Q::past - N1);                              // d(k - N1 + 2), contiguous
      out_ = dot<inc_taps>(k_.c.data(), d, Sum == FirSum::narrow || k_.narrow);  // eq. 13, unrolled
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
  static constexpr std::size_t inc_taps = taps - 1;
  Values k_{};
  T out_{};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
