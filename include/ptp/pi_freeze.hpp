// ptp/pi_freeze.hpp — parallel PI with the conditional-freeze integrator of paper 2, eq. 1.
//
//   u0 = KP x,  ui = KI integral(x dt),  u = sat(u0 + ui, u_s)
//   d(integral)/dt = 0  when |u0 + ui| > u_s and x ui >= 0, else x            (eq. 1)
//
// x is the PI input (the NCT deviation u_p in NCTF). Time is in seconds and the loop rate in Hz,
// as for every block. The state is the plain sum of x over the unfrozen samples, and
// ui = (KI / f_s) * sum: the per-sample gain KI / f_s is computed once in set_params, so small
// inputs still accumulate in fixed point (a period in seconds would not survive Q15.16).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "params.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of PiFreeze (independent of the scalar type). Units: in is the PI input's unit
/// (NCTF: pos per the velocity's time unit), cmd the output's (paper 2: A).
struct PiFreezeParams {
  double kp{0.0};                 ///< KP, cmd per in
  double ki_per_s{0.0};           ///< KI, cmd per (in s)
  double output_limit{0.0};       ///< u_s, cmd
  double sample_rate_hz{5000.0};  ///< loop rate

  static constexpr const char* block = "PiFreeze";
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
template <Scalar T>
class PiFreeze {
 public:
  using Params = PiFreezeParams;

  PiFreeze() = default;
  Status set_params(const Params& p) noexcept {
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
  [[nodiscard]] const ErrorInfo& last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] bool ready() const noexcept { return ready_; }
  void reset() noexcept {
    integral_ = T{};
    frozen_ = false;
    out_ = T{};
  }
  /// Preload the integrator so that ui = u (bumpless start from a known command).
  void preload(T u) noexcept { integral_ = ki_t_ > T{} ? saturate(u / ki_t_, ilimit_) : T{}; }

  [[nodiscard]] T step(T x_in) noexcept {
    const T x = safe_input(x_in);
    const T u0 = kp_ * x;
    const T ui = ki_t_ * integral_;
    const T sum = u0 + ui;
    frozen_ = abs(sum) > limit_ && same_sign_or_zero(x, ui);  // eq. 1: |u| > u_s and x ui >= 0
    if (!frozen_) integral_ = saturate(integral_ + x, ilimit_);
    out_ = saturate(sum, limit_);
    return out_;
  }
  [[nodiscard]] bool frozen() const noexcept { return frozen_; }
  /// The integrator state: the sum of x over the unfrozen samples (integral x dt times f_s).
  [[nodiscard]] T integral() const noexcept { return integral_; }
  /// ui = KI integral(x dt), the integral part of the output.
  [[nodiscard]] T integral_output() const noexcept { return ki_t_ * integral_; }
  /// The output of the last step.
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  T kp_{}, ki_t_{}, limit_{}, ilimit_{};
  T integral_{}, out_{};
  bool frozen_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
