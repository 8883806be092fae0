// ptp/pid_anti_windup.hpp — PI-D with an anti-windup integrator, the baseline of paper 2 (Fig. 7).
//
//   u = sat(KP e + KI integral(e dt) - KD v, u_s)
//
// The derivative acts on a measured velocity v (the motor side: docs/design_notes.md, the table side
// destabilises the X axis), not on the error, so reference steps cause no kick. Anti-windup:
// the integral is held while the output saturates in the direction of the error (conditional
// integration). The integral state is integral(e dt) in error units.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of PidAntiWindup (independent of the scalar type).
struct PidAntiWindupParams {
  double kp{0.0}, ki{0.0}, kd{0.0};  ///< >= 0
  double output_limit{0.0};          ///< u_s > 0
  double period{0.0};                ///< T > 0
  [[nodiscard]] Status validate() const noexcept {
    const auto ok = [](double v) { return v >= 0.0 && v <= max_coefficient; };
    if (!ok(kp) || !ok(ki) || !ok(kd)) return Status::invalid_parameter;
    if (!(output_limit > 0.0) || !std::isfinite(output_limit)) return Status::invalid_parameter;
    if (!(period > 0.0) || !(period <= 1e6)) return Status::invalid_parameter;
    return Status::ok;
  }
};

template <Scalar T>
class PidAntiWindup {
 public:
  using Params = PidAntiWindupParams;
  PidAntiWindup() = default;
  explicit PidAntiWindup(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    const Status s = p.validate();
    if (is_error(s)) return report(s, "PidAntiWindup::set_params");
    kp_ = from_double<T>(p.kp);
    ki_ = from_double<T>(p.ki);
    kd_ = from_double<T>(p.kd);
    limit_ = from_double<T>(p.output_limit);
    period_ = from_double<T>(p.period);
    // bounded only against overflow (Inf - Inf = NaN): with the derivative on the measured
    // velocity the integral must be able to cancel KD v, which can far exceed u_s
    ilimit_ = p.ki > 0.0 ? safe_limit<T>() : T{};
    return s;
  }
  void reset() noexcept { integral_ = T{}; }

  [[nodiscard]] T step(T e_in, T velocity_in) noexcept {
    const T e = safe_input(e_in), velocity = safe_input(velocity_in);
    const T u = kp_ * e + ki_ * integral_ - kd_ * velocity;
    const bool sat_hi = u > limit_, sat_lo = u < -limit_;
    if (!((sat_hi && e > T{}) || (sat_lo && e < T{}))) integral_ = saturate(integral_ + e * period_, ilimit_);
    return saturate(u, limit_);
  }
  [[nodiscard]] T integral() const noexcept { return integral_; }

 private:
  T kp_{}, ki_{}, kd_{}, limit_{}, period_{}, ilimit_{};
  T integral_{};
};

}  // namespace ptp
