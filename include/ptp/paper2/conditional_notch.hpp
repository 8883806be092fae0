// SPDX-License-Identifier: MIT
// ptp/paper2/conditional_notch.hpp — the conditional notch filter of paper 2, eq. 6, active only in the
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
// switching off keeps the correction y - x of that sample and ramps it to zero over
// `fade_samples` (a filter no longer runs: the fade costs one subtraction per sample).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../detail/cx_math.hpp"

namespace ptp {

template <Scalar T, std::size_t M, class Variant>
class NctfController;

/// Parameters of ConditionalNotch (independent of the scalar type). Units: pos is the loop's
/// position (error) unit, rates are pos per the velocity's time unit.
struct ConditionalNotchParams {
  double freq_hz{0.0};             ///< notch frequency, below sample_rate_hz / 2
  double zeta{1.0};                ///< zeta_notch (paper: 3; docs/design_notes.md: ~1 with gating)
  double sample_rate_hz{5000.0};   ///< loop rate
  double d_micro{0.0};             ///< micro-dynamic range, pos; 0 = never active
  double hysteresis{0.2};          ///< off above d_micro (1 + hysteresis)
  bool require_rest{true};         ///< also require |reference rate| <= rest_rate
  double rest_rate{0.0};           ///< rate threshold for "at rest", pos per time unit
  std::uint16_t fade_samples{16};  ///< fade length on switch-off; 0 = hard switch
  std::uint16_t dwell_samples{0};  ///< the on-conditions must hold this many samples in a row

  [[nodiscard]] constexpr bool operator==(const ConditionalNotchParams&) const noexcept = default;

  static constexpr const char* block = "ConditionalNotch";

  static constexpr const char* summary =
      "`ptp/paper2/conditional_notch.hpp`: the notch active only in the micro-dynamic range (paper 2, eq. "
      "6).";
  static constexpr auto fields() noexcept {
    using P = ConditionalNotchParams;
    return std::tuple{
        field("freq_hz", &P::freq_hz, "Hz", "notch frequency (eq. 6), below sample_rate_hz / 2")
            .greater_than(0),
        field("zeta", &P::zeta, "", "notch damping zeta_notch").greater_than(0).at_most(max_coefficient),
        field("sample_rate_hz", &P::sample_rate_hz, "Hz", "loop rate").greater_than(0).at_most(1e7),
        field("d_micro", &P::d_micro, "pos", "micro-dynamic range: on while |e| <= d_micro; 0 = never")
            .at_least(0)
            .at_most(max_signal),
        field("hysteresis", &P::hysteresis, "", "off above d_micro (1 + hysteresis)")
            .at_least(0)
            .at_most(1e3),
        field("require_rest", &P::require_rest, "", "also require |reference rate| <= rest_rate"),
        field("rest_rate", &P::rest_rate, "pos/t", "rate threshold for \"at rest\"")
            .at_least(0)
            .at_most(max_signal),
        field("fade_samples", &P::fade_samples, "samples", "fade length on switch-off; 0 = hard switch"),
        field("dwell_samples", &P::dwell_samples, "samples",
              "the on-conditions must hold this many samples")};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    const ErrorInfo e = check_fields(*this);
    if (is_ok(e.status) && !(freq_hz < 0.5 * sample_rate_hz))
      return field_error<ConditionalNotchParams>(Status::inconsistent, "freq_hz");  // above Nyquist
    return e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params designs the filter and resets it (inactive, no fade): call it at rest.
template <Scalar T>
class ConditionalNotch {
 public:
  using Params = ConditionalNotchParams;
  /// The filter in double, as designed (thread level).
  struct Design {
    double b0, b1, b2, a1, a2;  ///< normalised (a0 = 1)
  };
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T b0{}, a1{}, na2{};        ///< b0 = b2, a1 = b1, -a2
    T on{}, off{}, rest{};      ///< thresholds: on at |e| <= on, off above off; rest rate
    T fade_step{};              ///< 1 / fade_samples
    std::uint16_t fade_len{0};  ///< fade_samples
    std::uint16_t dwell{0};     ///< dwell_samples
  };
  using Coefficients = CoefficientSet<Values>;
  /// eq. 6 by Tustin with pre-warp.
  [[nodiscard]] static constexpr Design design(double freq_hz, double zeta, double fs) noexcept {
    const double w = 6.283185307179586 * freq_hz, period = 1.0 / fs;
    const double c = w / cx::tan(w * period / 2.0);
    const double c2 = c * c, w2 = w * w, a0 = c2 + 2.0 * zeta * w * c + w2;
    return {(c2 + w2) / a0, 2.0 * (w2 - c2) / a0, (c2 + w2) / a0, 2.0 * (w2 - c2) / a0,
            (c2 - 2.0 * zeta * w * c + w2) / a0};
  }

  ConditionalNotch() = default;
  /// A threshold |v| never exceeds: +Inf (NaN still fails it), or the fixed type's max().
  [[nodiscard]] static constexpr T no_limit() noexcept {
    if constexpr (std::numeric_limits<T>::has_infinity)
      return std::numeric_limits<T>::infinity();
    else
      return scalar_traits<T>::max();
  }
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 2>{
          {{"d_micro", p.d_micro * (1.0 + p.hysteresis), true}, {"rest_rate", p.rest_rate, true}}});
    if (is_error(e.status)) return diag_.reject(e);
    const Design c = design(p.freq_hz, p.zeta, p.sample_rate_hz);
    // extreme but individually valid parameters (zeta ~ 1e300, f ~ 1e-300) can design Inf/NaN
    for (double v : {c.b0, c.b1, c.b2, c.a1, c.a2})
      if (!cx::isfinite(v) || cx::fabs(v) > 4.0)
        return diag_.reject(field_error<Params>(Status::out_of_range, "zeta"));
    // design() gives b2 = b0 and b1 = a1 exactly (the same expressions): the step uses that
    if (c.b2 != c.b0 || c.b1 != c.a1) return diag_.reject(field_error<Params>(Status::inconsistent, "zeta"));
    b0_ = from_double<T>(c.b0);
    a1_ = from_double<T>(c.a1);
    na2_ = from_double<T>(-c.a2);
    // never in range when disabled (|e| >= 0 > lowest), always at rest when rest is not required
    on_ = p.d_micro > 0.0 ? from_double<T>(p.d_micro) : scalar_traits<T>::lowest();
    off_ = from_double<T>(p.d_micro * (1.0 + p.hysteresis));
    rest_ = p.require_rest ? from_double<T>(p.rest_rate) : no_limit();
    b0_next_ = b0_;
    rest_next_ = rest_;
    fade_len_ = p.fade_samples;
    fade_step_ = p.fade_samples > 0 ? from_double<T>(1.0 / p.fade_samples) : T{};
    dwell_ = p.dwell_samples;
    reset();
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept {
    s1_ = s2_ = T{};
    active_ = false;
    fade_left_ = 0;
    fade_corr_ = fade_dec_ = T{};
    held_ = 0;
    b0_ = b0_next_;  // an adopt() left waiting for a fade's end takes effect
    rest_ = rest_next_;
  }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    return detail::stamp(Values{b0_next_, a1_, na2_, on_, off_, rest_next_, fade_step_, fade_len_, dwell_},
                         ready_);
  }
  /// Switch to `c` between two samples, O(1), bumpless. Off or fading: the new filter and
  /// thresholds apply from the next step (a running fade goes on as it was). Active: the next
  /// step switches the filter off as when its conditions end (its last output, y - x of the old
  /// filter, then fade_samples steps to zero: the old b0 and state serve that one step), and the
  /// new filter comes on once the fade is over and its on-conditions hold for dwell_samples.
  /// A set with the same filter (another block's retune) leaves an active filter running.
  /// Costs the steps nothing: the hand-over lives in the rare fade-end path. Status::not_ready
  /// for a set no configured block produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "ConditionalNotch::adopt");
    const Values& k = c.data();
    b0_next_ = k.b0;
    rest_next_ = k.rest;
    const bool same_filter = k.b0 == b0_ && k.a1 == a1_ && k.na2 == na2_;
    if (active_ && same_filter) {
      rest_ = k.rest;  // the running filter already is the adopted one: it keeps running
    } else if (active_) {
      rest_ = forced_off();       // the next step takes the switch-off path with the old b0_ and s1_
    } else if (!(rest_ < T{})) {  // not in a forced fade: nothing waits for the fade's end
      b0_ = k.b0;
      rest_ = k.rest;
    }
    a1_ = k.a1;
    na2_ = k.na2;
    on_ = k.on;
    off_ = k.off;
    fade_step_ = k.fade_step;
    fade_len_ = k.fade_len;
    dwell_ = k.dwell;
    ready_ = true;
    return Status::ok;
  }

  /// Filter x (the command) given the loop error e and the reference rate.
  [[nodiscard]] T step(T x_in, T e, T ref_rate) noexcept {
    return step_bounded(safe_input(x_in), e, ref_rate);  // bounded: the state never overflows to Inf
  }
  [[nodiscard]] bool active() const noexcept { return active_; }
  /// Switched off and still ramping the last correction to zero.
  [[nodiscard]] bool fading() const noexcept { return !active_ && fade_left_ > 0; }

 private:
  template <Scalar, std::size_t, class>
  friend class NctfController;  // passes the PI's saturated output: already within safe_limit

  /// A filtered or fading output, saturated to +-limit when Limited (x itself is within it).
  template <bool Limited>
  [[nodiscard]] static constexpr T bound(T y, [[maybe_unused]] T limit) noexcept {
    if constexpr (Limited)
      return saturate(y, limit);
    else
      return y;
  }
  /// step() for x within +-safe_limit<T>(). Limited: the output stays within +-limit
  /// (NctfController passes the PI's output limit, which x is already within): only the
  /// filtered and the fading samples pay for the saturation, the common "off" sample does not.
  template <bool Limited = false>
  PTP_CLANG_INLINE [[nodiscard]] T step_bounded(T x, T e, T ref_rate, T limit = T{}) noexcept {
    // rest_ and on_ hold require_rest and enabled (set_params), so two compares decide; a NaN
    // rate is never at rest, a NaN error never in range
    const T ae = abs(e);
    const bool rest_ok = abs(ref_rate) <= rest_;
    if (!active_) {
      const bool want = rest_ok && ae <= on_;
      held_ = want ? (held_ < dwell_ ? static_cast<std::uint16_t>(held_ + 1) : held_) : std::uint16_t{0};
      if (want && held_ >= dwell_) {
        active_ = true;          // bumpless on: steady state for the current input, y = x
        s2_ = (b0_ + na2_) * x;  // (b2 - a2) x
        s1_ = s2_;               // (b1 - a1) x + s2, b1 = a1
        fade_left_ = 0;
        return x;
      }
      if (fade_left_ == 0) return x;  // off: the common case costs the two compares
      // fading out: the correction the filter made at the switch ramps down to zero
      fade_corr_ = fade_corr_ - fade_dec_;
      if (--fade_left_ == 0) return end_fade(x);
      return bound<Limited>(x + fade_corr_, limit);
    }
    if (!rest_ok || ae > off_) {
      active_ = false;  // off, bumpless: y - x of this sample, then fade_samples steps to zero
      held_ = 0;
      if (fade_len_ == 0) return end_fade(x);
      Accumulator<T> y = Accumulator<T>::of(b0_, x);
      y.add(s1_);
      const T corr = y.value() - x;
      fade_dec_ = corr * fade_step_;
      fade_corr_ = corr - fade_dec_;
      fade_left_ = static_cast<std::uint16_t>(fade_len_ - 1);
      return fade_left_ == 0 ? end_fade(x) : bound<Limited>(x + fade_corr_, limit);
    }
    // transposed direct form II of eq. 6 after Tustin, whose numerator is symmetric (b2 = b0)
    // and whose b1 equals a1: y = b0 x + s1, s1' = a1 (x - y) + s2, s2' = b0 x - a2 y —
    // three products per sample instead of five
    Accumulator<T> y = Accumulator<T>::of(b0_, x);
    y.add(s1_);
    const T out = y.value();
    Accumulator<T> n1 = Accumulator<T>::of(a1_, x - out);
    n1.add(s2_);
    Accumulator<T> n2 = Accumulator<T>::of(b0_, x);
    n2.mac(na2_, out);
    s1_ = n1.value();
    s2_ = n2.value();
    return bound<Limited>(out, limit);  // the filter state keeps the unsaturated y
  }
  // A rest threshold no rate meets (NaN neither): the notch stays off until end_fade().
  [[nodiscard]] static constexpr T forced_off() noexcept { return scalar_traits<T>::lowest(); }
  // The fade is over: what an adopt() while active left waiting takes effect (otherwise these
  // are the values already in use)
  constexpr T end_fade(T x) noexcept {
    b0_ = b0_next_;
    rest_ = rest_next_;
    return x;
  }

  T b0_{}, a1_{}, na2_{};  // b0 = b2, a1 = b1, -a2
  T s1_{}, s2_{};
  T on_{scalar_traits<T>::lowest()}, off_{}, rest_{};
  T b0_next_{}, rest_next_{};                 // adopt(): b0 and rest from the end of the current fade on
  T fade_step_{}, fade_corr_{}, fade_dec_{};  // 1 / fade_samples; the correction left, its decrement
  std::uint16_t fade_len_{0}, fade_left_{0}, dwell_{0}, held_{0};
  bool active_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
