// SPDX-License-Identifier: MIT
// ptp/paper1/fir_increment.hpp — look-ahead FIR feedforward on reference increments (our form of eq. 13).
//
// FirIncrement<T, N1, N2>:
//   v(k) = sum_{j=-(N1-1)..N2} c_j (x_r(k+j) - x_r(k+j-1))
//   Zero DC gain by construction (a constant reference has zero increments), so eq. 16 is not
//   needed, and the increments are small numbers: the least-squares fit is far better
//   conditioned than on absolute positions. Needs a queue with Past >= N1 + 1.
//   Equivalent to eq. 13 with N1 + 1 past taps w_i = c_i - c_{i+1} (sum w = 0).
//   The increments are the queue's, formed exactly in integers (LookaheadQueue): the output does
//   not depend on where the axis is.
//
// Coefficients are kept apart from the state (the queue); fixed point sums in the wide
// accumulator and rounds once at the end (see fixed.hpp); when the coefficients' sum of |raw|
// values proves that the narrow register cannot overflow, set_params selects it.
//
// Interrupt: step(), reset(), the accessors. set_params: thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>

#include "../core/coefficients.hpp"
#include "../core/dot.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of FirIncrement<T, N1, N2> with Taps = N1 + N2. Units: cmd per pos (of increment).
template <std::size_t Taps>
struct FirIncrementParams {
  std::array<double, Taps> c{};  ///< c_{-(N1-1)} ... c_{N2}, cmd per pos

  static constexpr const char* block = "FirIncrement";

  static constexpr const char* summary =
      "`ptp/paper1/fir_increment.hpp`: look-ahead FIR feedforward on reference increments, our form of eq. "
      "13.";
  static constexpr const char* reference_args = "<Taps>";  // docs/blocks.md's table title
  static constexpr const char* reference_note =            // docs/blocks.md, under the table's title
      "`Taps` = N1 + N2 of `FirIncrement<T, N1, N2>`.";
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
  /// What set_params computes (coefficients.hpp).
  struct Values {
    std::array<T, taps> c{};  ///< c_j on d(k - N1 + 1) ... d(k + N2)
    bool narrow{false};       ///< fixed point: the int32 (Q15) register is exact for these c
  };
  using Coefficients = CoefficientSet<Values>;

  FirIncrement() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status)) e = check_representable<T, Params>("c", p.c);
    if (is_error(e.status)) return diag_.reject(e);
    for (std::size_t i = 0; i < taps; ++i) k_.c[i] = from_double<T>(p.c[i]);
    k_.narrow = narrow_fits<T>(raw_l1(k_.c));
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { out_ = T{}; }
  /// What the step multiplies: c_j on the increments d(k - N1 + 1) ... d(k + N2).
  [[nodiscard]] const std::array<T, taps>& increment_weights() const noexcept { return k_.c; }
  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(taps). The block has no state (its window is the
  /// queue's), so the next output is the new FIR's: not bumpless, by the change of the weights
  /// times the window's increments (zero at rest). Status::not_ready for a set no configured block
  /// produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "FirIncrement::adopt");
  }

  /// sum_j c_j d(k + j) over the queue's increments.
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::past >= N1 + 1, "ptp::FirIncrement: the queue needs Past >= N1 + 1 (d(k - N1 + 1))");
    static_assert(Q::future >= N2, "ptp::FirIncrement: the queue needs Future >= N2 (d(k + N2))");
    const T* d = q.increments() + (Q::past - N1 - 1);  // d(k - N1 + 1), contiguous
    out_ = dot<taps>(k_.c.data(), d, k_.narrow);
    return out_;
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(*in.queue);
  }
  /// The output of the last step (for logging a block's share of the command).
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  Values k_{};
  T out_{};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
