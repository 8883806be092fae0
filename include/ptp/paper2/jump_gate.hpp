// SPDX-License-Identifier: MIT
// ptp/paper2/jump_gate.hpp — a reference rate without the impulse of a jump, for CM-NCTF (paper 2).
//
// The Continuous Motion law feeds the reference rate forward (up = (dx_r - dx) - NCT(e)). When the
// rate is the reference's backward difference, a step of the reference becomes a one-sample
// impulse Delta / T, and CM turns it into a current kick KP Delta / T. The kick does not move the
// axis by Delta: the NCT term already closes the jumped error e = Delta. It only kicks the table
// against the pre-sliding spring and the nut mode, which ring (docs/paper2.md: a 100 nm step on X
// falls back 88 nm). A jump has no rate to follow, so the gate passes the rate on except for the
// first sample of a reference that leaves rest, which it replaces by 0. Steps then get the
// conventional law (smooth in paper 2's Fig. 14) and continuous motion keeps CM's feed-forward: a
// move that starts from rest loses one sample of it.
//
// Place it between the rate and the controller: u = nctf.step(x_r, gate.step(dx_r), x, dx).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"

namespace ptp {

/// Parameters of JumpGate. Units: pos per the rate's time unit (the controller's).
struct JumpGateParams {
  double rest_rate{0.0};  ///< |rate| at or below this is rest (0: exactly zero, a held reference)

  [[nodiscard]] constexpr bool operator==(const JumpGateParams&) const noexcept = default;

  static constexpr const char* block = "JumpGate";

  static constexpr const char* summary =
      "`ptp/paper2/jump_gate.hpp`: a reference rate without the impulse of a jump, for CM-NCTF (paper 2).";
  static constexpr auto fields() noexcept {
    return std::tuple{field("rest_rate", &JumpGateParams::rest_rate, "pos/t",
                            "|rate| at or below this is rest; the first rate after rest is dropped")
                          .at_least(0)
                          .at_most(max_signal)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// rate -> rate, with the first sample after rest replaced by 0. set_params keeps the state.
template <Scalar T>
class JumpGate {
 public:
  using Params = JumpGateParams;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T rest{};  ///< rest rate, pos/t
  };
  using Coefficients = CoefficientSet<Values>;

  JumpGate() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 1>{{{"rest_rate", p.rest_rate, true}}});
    if (is_error(e.status)) return diag_.reject(e);
    k_.rest = from_double<T>(p.rest_rate);
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  /// At rest: the next rate that is not rest is dropped.
  constexpr void reset() noexcept {
    at_rest_ = true;
    dropped_ = false;
  }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(1); keeps whether the reference is at rest (bumpless).
  /// Status::not_ready for a set no configured block produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "JumpGate::adopt");
  }

  /// The rate to feed forward this sample (bounded: see safe_limit; NaN is not rest).
  [[nodiscard]] T step(T rate_in) noexcept {
    const T rate = safe_input(rate_in);
    const bool rest = abs(rate) <= k_.rest;
    dropped_ = at_rest_ && !rest;
    at_rest_ = rest;
    return dropped_ ? T{} : rate;
  }
  /// The last step dropped its rate (a jump from rest).
  [[nodiscard]] bool dropped() const noexcept { return dropped_; }

 private:
  Values k_{};
  bool at_rest_{true};
  bool dropped_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
