// SPDX-License-Identifier: MIT
// ptp/paper2/pid_anti_windup.hpp — PI-D with an anti-windup integrator, the baseline of paper 2 (Fig. 7).
//
//   u = sat(KP e + KI integral(e dt) - KD v, u_s)
//
// The derivative acts on a measured velocity v (the motor side: docs/design_notes.md, the table side
// destabilises the X axis), not on the error, so reference steps cause no kick. Anti-windup:
// the integral is held while the output saturates in the direction of the error (conditional
// integration). Time is in seconds, the loop rate in Hz; the state is the sum of e over the
// integrating samples and ui = (KI / f_s) * sum, as in PiFreeze.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of PidAntiWindup (independent of the scalar type). Units: pos is the error's unit,
/// vel the measured velocity's, cmd the output's (paper 2: um, um/ms, A).
struct PidAntiWindupParams {
  double kp{0.0};                 ///< KP, cmd per pos
  double ki_per_s{0.0};           ///< KI, cmd per (pos s)
  double kd{0.0};                 ///< KD, cmd per vel (on the measured velocity)
  double output_limit{0.0};       ///< u_s, cmd
  double sample_rate_hz{5000.0};  ///< loop rate

  static constexpr const char* block = "PidAntiWindup";

  static constexpr const char* summary =
      "`ptp/paper2/pid_anti_windup.hpp`: PI-D with an anti-windup integrator, paper 2's baseline (Fig. 7).";
  static constexpr auto fields() noexcept {
    using P = PidAntiWindupParams;
    return std::tuple{
        field("kp", &P::kp, "cmd/pos", "proportional gain KP").at_least(0).at_most(max_coefficient),
        field("ki_per_s", &P::ki_per_s, "cmd/(pos s)", "integral gain KI").at_least(0).at_most(1e12),
        field("kd", &P::kd, "cmd/vel", "derivative gain KD, on the measured velocity")
            .at_least(0)
            .at_most(max_coefficient),
        field("output_limit", &P::output_limit, "cmd", "u_s: output limit")
            .greater_than(0)
            .at_most(max_signal),
        field("sample_rate_hz", &P::sample_rate_hz, "Hz", "loop rate").greater_than(0).at_most(1e7)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    const ErrorInfo e = check_fields(*this);
    if (is_ok(e.status) && !(ki_per_s / sample_rate_hz <= max_coefficient))
      return field_error<PidAntiWindupParams>(Status::invalid_parameter, "ki_per_s");
    return e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params keeps the integral output ui (bumpless when KI changes at rest). adopt() takes a
/// coefficient set prepared on another instance in O(1) and keeps the whole command (bumpless for
/// KP and KD too), for the control interrupt (see PiFreeze and mailbox.hpp).
template <Scalar T>
class PidAntiWindup {
 public:
  using Params = PidAntiWindupParams;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T kp{};             ///< KP
    T ki_per_sample{};  ///< KI / f_s
    T kd{};             ///< KD
    T limit{};          ///< u_s
    T ilimit{};         ///< the integrator's bound
  };
  using Coefficients = CoefficientSet<Values>;
  PidAntiWindup() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    const double ki_t = p.ki_per_s / p.sample_rate_hz;
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 4>{
          {{"kp", p.kp}, {"ki_per_s", ki_t}, {"kd", p.kd}, {"output_limit", p.output_limit}}});
    if (is_error(e.status)) return diag_.reject(e);
    const T ui = ki_t_ * integral_;
    kp_ = from_double<T>(p.kp);
    ki_t_ = from_double<T>(ki_t);
    kd_ = from_double<T>(p.kd);
    limit_ = from_double<T>(p.output_limit);
    // bounded only against overflow (Inf - Inf = NaN): with the derivative on the measured
    // velocity the integral must be able to cancel KD v, which can far exceed u_s
    ilimit_ = p.ki_per_s > 0.0 ? safe_limit<T>() : T{};
    integral_ = ki_t_ > T{} ? saturate(ui / ki_t_, ilimit_) : T{};
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { integral_ = out_ = e_last_ = v_last_ = T{}; }

  /// This block's gains, for another instance's adopt() (invalid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    return detail::stamp(Values{kp_, ki_t_, kd_, limit_, ilimit_}, ready_);
  }
  /// Switch to `c` between two samples, bumpless: the integrator is preloaded so that the last
  /// inputs give the same unsaturated command KP e + ui - KD v as before (not possible with
  /// KI = 0). Status::not_ready for a set that no configured block produced (nothing changes).
  /// Interrupt, O(1).
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "PidAntiWindup::adopt");
    const T sum = kp_ * e_last_ + ki_t_ * integral_ - kd_ * v_last_;
    kp_ = c.data().kp;
    ki_t_ = c.data().ki_per_sample;
    kd_ = c.data().kd;
    limit_ = c.data().limit;
    ilimit_ = c.data().ilimit;
    const T ui = sum - kp_ * e_last_ + kd_ * v_last_;
    integral_ = ki_t_ > T{} ? saturate(ui / ki_t_, ilimit_) : T{};
    ready_ = true;
    return Status::ok;
  }

  /// As a block of a PositionLoop: the error and the measured velocity come with the input.
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(in.error, in.velocity);
  }
  [[nodiscard]] T step(T e_in, T velocity_in) noexcept {
    const T e = safe_input(e_in), velocity = safe_input(velocity_in);
    e_last_ = e;  // for a bumpless adopt()
    v_last_ = velocity;
    const T u = kp_ * e + ki_t_ * integral_ - kd_ * velocity;
    const bool sat_hi = u > limit_, sat_lo = u < -limit_;
    if (!((sat_hi && e > T{}) || (sat_lo && e < T{}))) integral_ = saturate(integral_ + e, ilimit_);
    out_ = saturate(u, limit_);
    return out_;
  }
  /// The integrator state: the sum of e over the integrating samples (integral e dt times f_s).
  [[nodiscard]] T integral() const noexcept { return integral_; }
  [[nodiscard]] T integral_output() const noexcept { return ki_t_ * integral_; }
  /// The output of the last step.
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  T kp_{}, ki_t_{}, kd_{}, limit_{}, ilimit_{};
  T integral_{}, out_{}, e_last_{}, v_last_{};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
