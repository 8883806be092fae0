// SPDX-License-Identifier: MIT
// ptp/paper1/one_pole_tail.hpp — a one-pole feedforward regressor on reference increments.
//
//   q(k) = a q(k-1) + (1 - a) (x_r(k) - x_r(k-1)),   v(k) = c q(k)
//
// Extension beyond paper 1 (docs/design_notes.md): after a move the ideal feedforward keeps a tail while
// the drive's velocity integrator unwinds (time constant 1/kvi), and a FIR falls silent N1
// samples after the move. With a = exp(-kvi T) this regressor carries that tail; fit c together
// with the FIR coefficients (one more column in the least squares). Zero output at rest.
// The (1 - a) normalisation keeps |q| <= max |increment|, so fixed point cannot overflow.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of OnePoleTail. Units: pos and cmd as the loop's position and command units.
struct OnePoleTailParams {
  double pole{0.0};  ///< a = exp(-kvi T), dimensionless
  double gain{0.0};  ///< c, cmd per pos (of increment)

  static constexpr const char* block = "OnePoleTail";

  static constexpr const char* summary =
      "`ptp/paper1/one_pole_tail.hpp`: a one-pole feedforward term on the reference increments (the drive "
      "integrator's tail).";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("pole", &OnePoleTailParams::pole, "", "pole a = exp(-kvi T)").at_least(0).less_than(1),
        field("gain", &OnePoleTailParams::gain, "cmd/pos", "gain c (fitted with the FIR)")
            .at_least(-max_coefficient)
            .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params changes the coefficients and keeps the regressor state q.
template <Scalar T>
class OnePoleTail {
 public:
  using Params = OnePoleTailParams;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T a{};  ///< pole
    T b{};  ///< 1 - pole
    T c{};  ///< gain, cmd per pos
  };
  using Coefficients = CoefficientSet<Values>;
  /// The pole for a corner of `rad_per_s` at sample period `period_s`.
  [[nodiscard]] static double pole_for(double rad_per_s, double period_s) noexcept {
    return std::exp(-rad_per_s * period_s);
  }

  OnePoleTail() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 2>{{{"pole", p.pole}, {"gain", p.gain}}});
    if (is_error(e.status)) return diag_.reject(e);
    k_.a = from_double<T>(p.pole);
    k_.b = from_double<T>(1.0 - p.pole);
    k_.c = from_double<T>(p.gain);
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { q_ = T{}; }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(1). Keeps the state q (the filtered increments): the
  /// next output is the new model on the same history, c' q, a change of (c' - c) q, which is
  /// zero at rest (q decays to 0). Status::not_ready for a set no configured block produced
  /// (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "OnePoleTail::adopt");
  }

  /// Advance with the increment x_r(k) - x_r(k-1); returns c q(k).
  [[nodiscard]] T step_increment(T dx) noexcept {
    Accumulator<T> acc = Accumulator<T>::of(k_.a, q_);  // from the product: no add of a zero
    acc.mac(k_.b, dx);
    q_ = acc.value();
    return k_.c * q_;
  }
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::past >= 2, "ptp::OnePoleTail: the queue needs Past >= 2 (the increment d(k))");
    return step_increment(q.increment(0));
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(*in.queue);
  }
  [[nodiscard]] T state() const noexcept { return q_; }
  /// The output of the last step (for logging a block's share of the command), recomputed from
  /// the stored state: the step stores one value, not two. After set_params it applies the new
  /// gain to the last state.
  [[nodiscard]] T output() const noexcept { return k_.c * q_; }

 private:
  Values k_{};
  T q_{};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
