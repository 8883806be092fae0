// ptp/conditional_notch.hpp — the conditional notch filter of paper 2, eq. 6, active only in the
// micro-dynamic range.
//
//   G(s) = (s^2 + w^2) / (s^2 + 2 zeta w s + w^2)                                      (eq. 6)
//   Tustin with pre-warp at w: s = c (z - 1)/(z + 1), c = w / tan(w T / 2), so the notch
//   lands exactly on w. DC gain 1.
//
// Condition (docs/design_notes.md): on while |e| <= d_micro and (optionally) the reference is at rest,
// off again when |e| > d_micro (1 + hysteresis) or the reference moves; with a dwell, the
// on-conditions must hold for dwell_samples in a row (not during a step's transient). Bumpless: switching on
// starts the filter in its steady state for the current input (output = input, no kick);
// switching off cross-fades from the filtered to the raw signal over `fade_samples`.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstdint>

#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of ConditionalNotch (independent of the scalar type).
struct ConditionalNotchParams {
  double freq_hz{0.0};          ///< notch frequency (> 0, below Nyquist)
  double zeta{1.0};             ///< zeta_notch > 0 (paper: 3; docs/design_notes.md: ~1 with gating)
  double sample_rate_hz{5000.0};
  double d_micro{0.0};          ///< micro-dynamic range (error units), >= 0; 0 = never active
  double hysteresis{0.2};       ///< off above d_micro (1 + hysteresis), >= 0
  bool require_rest{true};      ///< also require |reference rate| <= rest_rate
  double rest_rate{0.0};        ///< rate threshold for "at rest" (>= 0)
  std::uint16_t fade_samples{16};  ///< cross-fade length on switch-off (0 = hard switch)
  std::uint16_t dwell_samples{0};  ///< the on-conditions must hold this many samples in a row
  [[nodiscard]] Status validate() const noexcept {
    const auto fin = [](double v) { return std::isfinite(v); };
    if (!(sample_rate_hz > 0.0) || !fin(sample_rate_hz)) return Status::invalid_parameter;
    if (!(freq_hz > 0.0) || !(freq_hz < 0.5 * sample_rate_hz)) return Status::invalid_parameter;
    if (!(zeta > 0.0) || !fin(zeta)) return Status::invalid_parameter;
    if (!(d_micro >= 0.0) || !fin(d_micro) || !(hysteresis >= 0.0) || !fin(hysteresis)) return Status::invalid_parameter;
    if (!(rest_rate >= 0.0) || !fin(rest_rate)) return Status::invalid_parameter;
    return Status::ok;
  }
};

template <Scalar T>
class ConditionalNotch {
 public:
  using Params = ConditionalNotchParams;
  struct Coefficients {
    double b0, b1, b2, a1, a2;  ///< normalised (a0 = 1)
  };
  /// eq. 6 by Tustin with pre-warp.
  [[nodiscard]] static Coefficients design(double freq_hz, double zeta, double fs) noexcept {
    const double w = 6.283185307179586 * freq_hz, period = 1.0 / fs;
    const double c = w / std::tan(w * period / 2.0);
    const double c2 = c * c, w2 = w * w, a0 = c2 + 2.0 * zeta * w * c + w2;
    return {(c2 + w2) / a0, 2.0 * (w2 - c2) / a0, (c2 + w2) / a0, 2.0 * (w2 - c2) / a0, (c2 - 2.0 * zeta * w * c + w2) / a0};
  }

  ConditionalNotch() = default;
  explicit ConditionalNotch(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    const Status s = p.validate();
    if (is_error(s)) return report(s, "ConditionalNotch::set_params");
    const Coefficients c = design(p.freq_hz, p.zeta, p.sample_rate_hz);
    // extreme but individually valid parameters (zeta ~ 1e300, f ~ 1e-300) can design Inf/NaN
    for (double v : {c.b0, c.b1, c.b2, c.a1, c.a2})
      if (!std::isfinite(v) || std::fabs(v) > 4.0) return report(Status::out_of_range, "ConditionalNotch::set_params");
    b0_ = from_double<T>(c.b0);
    b1_ = from_double<T>(c.b1);
    b2_ = from_double<T>(c.b2);
    a1_ = from_double<T>(c.a1);
    a2_ = from_double<T>(c.a2);
    on_ = from_double<T>(p.d_micro);
    off_ = from_double<T>(p.d_micro * (1.0 + p.hysteresis));
    rest_ = from_double<T>(p.rest_rate);
    require_rest_ = p.require_rest;
    enabled_ = p.d_micro > 0.0;
    fade_len_ = p.fade_samples;
    fade_step_ = p.fade_samples > 0 ? from_double<T>(1.0 / p.fade_samples) : T{};
    dwell_ = p.dwell_samples;
    reset();
    return s;
  }
  void reset() noexcept {
    s1_ = s2_ = T{};
    active_ = false;
    fade_left_ = 0;
    fade_w_ = T{};
    held_ = 0;
  }

  /// Filter x (the command) given the loop error e and the reference rate.
  [[nodiscard]] T step(T x_in, T e, T ref_rate) noexcept {
    const T x = safe_input(x_in);  // bounded: the filter state can never overflow to Inf
    const bool rest_ok = !require_rest_ || abs(ref_rate) <= rest_;
    const T ae = abs(e);
    const bool want = enabled_ && rest_ok && ae <= on_;
    held_ = want ? (held_ < dwell_ ? static_cast<std::uint16_t>(held_ + 1) : held_) : std::uint16_t{0};
    if (!active_ && want && held_ >= dwell_) {
      active_ = true;  // bumpless on: steady state for the current input, y = x
      s2_ = (b2_ - a2_) * x;
      s1_ = (b1_ - a1_) * x + s2_;
      fade_left_ = 0;
    } else if (active_ && (!rest_ok || ae > off_)) {
      active_ = false;  // off: fade from the filtered output to the raw input
      fade_left_ = fade_len_;
      fade_w_ = one<T>();
    }
    if (!active_ && fade_left_ == 0) return x;
    Accumulator<T> y;
    y.mac(b0_, x);
    y.add(s1_);
    const T out = y.value();
    Accumulator<T> n1;
    n1.mac(b1_, x);
    n1.mac(-a1_, out);
    n1.add(s2_);
    Accumulator<T> n2;
    n2.mac(b2_, x);
    n2.mac(-a2_, out);
    s1_ = n1.value();
    s2_ = n2.value();
    if (active_) return out;
    // fading out: w * filtered + (1 - w) * raw, w from 1 down to 0
    fade_w_ = fade_w_ - fade_step_;
    if (--fade_left_ == 0 || fade_w_ < T{}) {
      fade_left_ = 0;
      return x;
    }
    return x + fade_w_ * (out - x);
  }
  [[nodiscard]] bool active() const noexcept { return active_; }

 private:
  T b0_{}, b1_{}, b2_{}, a1_{}, a2_{};
  T s1_{}, s2_{};
  T on_{}, off_{}, rest_{};
  T fade_step_{}, fade_w_{};
  std::uint16_t fade_len_{0}, fade_left_{0}, dwell_{0}, held_{0};
  bool require_rest_{true}, enabled_{false}, active_{false};
};

}  // namespace ptp
