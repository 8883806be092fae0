// SPDX-License-Identifier: MIT
// ptp/paper2/pi_freeze.hpp — parallel PI with the conditional-freeze integrator of paper 2, eq. 1.
//
//   u0 = KP x,  ui = KI integral(x dt),  u = sat(u0 + ui, u_s)
//   d(integral)/dt = 0  when |u0 + ui| > u_s and x ui >= 0, else x            (eq. 1)
//
// x is the PI input (the NCT deviation u_p in NCTF). Time is in seconds and the loop rate in Hz,
// as for every block. The state is the plain sum of x over the unfrozen samples, and
// ui = (KI / f_s) * sum: the per-sample gain KI / f_s is computed once in set_params, so small
// inputs still accumulate in fixed point (a period in seconds would not survive Q15.16).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"

namespace ptp {

/// Parameters of PiFreeze (independent of the scalar type). Units: in is the PI input's unit
/// (NCTF: pos per the velocity's time unit), cmd the output's (paper 2: A).
struct PiFreezeParams {
  double kp{0.0};                 ///< KP, cmd per in
  double ki_per_s{0.0};           ///< KI, cmd per (in s)
  double output_limit{0.0};       ///< u_s, cmd
  double sample_rate_hz{5000.0};  ///< loop rate

  static constexpr const char* block = "PiFreeze";

  static constexpr const char* summary =
      "`ptp/paper2/pi_freeze.hpp`: parallel PI with the conditional-freeze integrator (paper 2, eq. 1).";
  static constexpr const char* reference_note =  // docs/blocks.md, under the table's title
      "At least one of `kp`, `ki_per_s` is non-zero.";
  static constexpr auto fields() noexcept {
    using P = PiFreezeParams;
    return std::tuple{
        field("kp", &P::kp, "cmd/in", "proportional gain KP (eq. 3)").at_least(0).at_most(max_coefficient),
        field("ki_per_s", &P::ki_per_s, "cmd/(in s)", "integral gain KI (eq. 3)").at_least(0).at_most(1e12),
        field("output_limit", &P::output_limit, "cmd", "u_s: output limit and freeze threshold (eq. 1)")
            .greater_than(0)
            .at_most(max_signal),
        field("sample_rate_hz", &P::sample_rate_hz, "Hz", "loop rate").greater_than(0).at_most(1e7)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    const ErrorInfo e = check_fields(*this);
    if (is_ok(e.status) && kp == 0.0 && ki_per_s == 0.0)
      return field_error<PiFreezeParams>(Status::invalid_parameter, "kp");  // no gain at all
    if (is_ok(e.status) && !(ki_per_s / sample_rate_hz <= max_coefficient))
      return field_error<PiFreezeParams>(Status::invalid_parameter, "ki_per_s");
    return e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params keeps the integrator's output ui (the sum is rescaled to the new KI), so a change
/// of KI at rest does not move the command; a change of KP moves it by the change of KP x only.
/// adopt() takes a coefficient set prepared on another instance (set_params there, in the main
/// loop) in O(1), without design math, for the control interrupt, and keeps the whole command
/// (bumpless for KP too); ptp::Mailbox carries the set between them (mailbox.hpp).
template <Scalar T>
class PiFreeze {
 public:
  using Params = PiFreezeParams;
  /// What set_params computes (coefficients.hpp). Only a configured block hands out a valid
  /// set (coefficients()); adopt() refuses any other.
  struct Values {
    T kp{};             ///< KP
    T ki_per_sample{};  ///< KI / f_s
    T limit{};          ///< u_s
    T ilimit{};         ///< the integrator's bound
  };
  using Coefficients = CoefficientSet<Values>;

  PiFreeze() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    const double ki_t = p.ki_per_s / p.sample_rate_hz;
    if (is_ok(e.status))
      e = check_representable<T, Params>(
          std::array<Converted, 3>{{{"kp", p.kp}, {"ki_per_s", ki_t}, {"output_limit", p.output_limit}}});
    if (is_error(e.status)) return diag_.reject(e);
    const T ui = integral_output();
    kp_ = from_double<T>(p.kp);
    ki_t_ = from_double<T>(ki_t);
    limit_ = from_double<T>(p.output_limit);
    // bounded only against overflow (Inf - Inf = NaN); eq. 1 itself prevents windup
    ilimit_ = p.ki_per_s > 0.0 ? safe_limit<T>() : T{};
    preload(ui);
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  constexpr void reset() noexcept {
    integral_ = x_last_ = T{};
    frozen_ = false;
    out_ = T{};
  }
  /// Preload the integrator so that ui = u (bumpless start from a known command).
  constexpr void preload(T u) noexcept { integral_ = ki_t_ > T{} ? saturate(u / ki_t_, ilimit_) : T{}; }

  /// This block's gains, for another instance's adopt() (invalid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    return detail::stamp(Values{kp_, ki_t_, limit_, ilimit_}, ready_);
  }
  /// Switch to `c` between two samples, bumpless: the integrator is preloaded so that the last
  /// input gives the same unsaturated command KP x + ui with the new gains as with the old ones
  /// (exact up to the scalar type's rounding; not possible with KI = 0, where the command moves
  /// by the change of KP x). Status::not_ready for a set that no configured block produced
  /// (nothing changes).
  /// Interrupt, O(1).
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "PiFreeze::adopt");
    const T sum = kp_ * x_last_ + ki_t_ * integral_;
    kp_ = c.data().kp;
    ki_t_ = c.data().ki_per_sample;
    limit_ = c.data().limit;
    ilimit_ = c.data().ilimit;
    preload(sum - kp_ * x_last_);
    ready_ = true;
    return Status::ok;
  }

  [[nodiscard]] T step(T x_in) noexcept {
    const T x = safe_input(x_in);
    x_last_ = x;  // for a bumpless adopt()
    const T u0 = kp_ * x;
    const T ui = ki_t_ * integral_;
    const T sum = u0 + ui;
    const bool over = !(abs(sum) <= limit_);     // one compare serves eq. 1 and the output limit
    frozen_ = over && same_sign_or_zero(x, ui);  // eq. 1: |u| > u_s and x ui >= 0
    if (!frozen_) integral_ = saturate(integral_ + x, ilimit_);
    out_ = over ? saturate(sum, limit_) : sum;
    return out_;
  }
  [[nodiscard]] bool frozen() const noexcept { return frozen_; }
  /// |u| limit u_s (the output never passes it).
  [[nodiscard]] T output_limit() const noexcept { return limit_; }
  /// The integrator state: the sum of x over the unfrozen samples (integral x dt times f_s).
  [[nodiscard]] T integral() const noexcept { return integral_; }
  /// ui = KI integral(x dt), the integral part of the output.
  [[nodiscard]] constexpr T integral_output() const noexcept { return ki_t_ * integral_; }
  /// The output of the last step.
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  T kp_{}, ki_t_{}, limit_{}, ilimit_{};
  T integral_{}, out_{}, x_last_{};
  bool frozen_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
