// ptp/pi_freeze.hpp — parallel PI with the conditional-freeze integrator of paper 2, eq. 1.
//
//   u0 = KP x,  ui = KI integral(x dt),  u = sat(u0 + ui, u_s)
//   d(integral)/dt = 0  when |u0 + ui| > u_s and x ui >= 0, else x            (eq. 1)
//
// x is the PI input (the NCT deviation u_p in NCTF). The integral state holds integral(x dt)
// in input units, so small inputs still accumulate in fixed point; ui = KI * state.
// KI * T and the limit are computed once in set_params.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of PiFreeze (independent of the scalar type).
struct PiFreezeParams {
  double kp{0.0};             ///< KP >= 0
  double ki{0.0};             ///< KI >= 0 (per time unit)
  double output_limit{0.0};   ///< u_s > 0
  double period{0.0};         ///< sample period T > 0 (same time unit as KI)
  [[nodiscard]] Status validate() const noexcept {
    const auto fin = [](double v) { return std::isfinite(v); };
    if (!(kp >= 0.0) || !(ki >= 0.0) || !(kp <= max_coefficient) || !(ki <= max_coefficient)) return Status::invalid_parameter;
    if (!(output_limit > 0.0) || !fin(output_limit)) return Status::invalid_parameter;
    if (!(period > 0.0) || !(period <= 1e6)) return Status::invalid_parameter;
    if (kp == 0.0 && ki == 0.0) return Status::invalid_parameter;
    return Status::ok;
  }
};

template <Scalar T>
class PiFreeze {
 public:
  using Params = PiFreezeParams;

  PiFreeze() = default;
  explicit PiFreeze(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    const Status s = p.validate();
    if (is_error(s)) return report(s, "PiFreeze::set_params");
    kp_ = from_double<T>(p.kp);
    ki_ = from_double<T>(p.ki);
    period_ = from_double<T>(p.period);
    limit_ = from_double<T>(p.output_limit);
    // bounded only against overflow (Inf - Inf = NaN); eq. 1 itself prevents windup
    ilimit_ = p.ki > 0.0 ? safe_limit<T>() : T{};
    ready_ = true;
    return s;
  }
  [[nodiscard]] bool ready() const noexcept { return ready_; }
  void reset() noexcept {
    integral_ = T{};
    frozen_ = false;
  }
  /// Preload the integrator so that ui = u (bumpless start from a known command).
  void preload(T u) noexcept { integral_ = ki_ > T{} ? u / ki_ : T{}; }

  [[nodiscard]] T step(T x_in) noexcept {
    const T x = safe_input(x_in);
    const T u0 = kp_ * x;
    const T ui = ki_ * integral_;
    const T sum = u0 + ui;
    frozen_ = abs(sum) > limit_ && !((x < T{}) != (ui < T{}) && x != T{} && ui != T{});  // eq. 1: x ui >= 0
    if (!frozen_) integral_ = saturate(integral_ + x * period_, ilimit_);
    return saturate(sum, limit_);
  }
  [[nodiscard]] bool frozen() const noexcept { return frozen_; }
  [[nodiscard]] T integral() const noexcept { return integral_; }
  [[nodiscard]] T integral_output() const noexcept { return ki_ * integral_; }

 private:
  T kp_{}, ki_{}, period_{}, limit_{}, ilimit_{};
  T integral_{};
  bool frozen_{false};
  bool ready_{false};
};

}  // namespace ptp
