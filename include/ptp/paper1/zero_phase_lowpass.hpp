// SPDX-License-Identifier: MIT
// ptp/paper1/zero_phase_lowpass.hpp — zero-phase Butterworth low-pass, forward-backward over a stored record.
//
// The ILC learning band (docs/design_notes.md): a causal filter inside the learning loop adds phase and
// diverges; a leaky filter on v-hat stalls. Filtering the stored update forward and then
// backward cancels the phase exactly (magnitude squared: a 2S-pole design gives a 4S-pole
// zero-phase response with -6 dB at the cut-off). Runs in place between cycles.
//
// Design (double, in set_params): Butterworth of order 2S, bilinear transform with pre-warp;
// S second-order sections in transposed direct form II. Each pass starts from the filter's
// steady state for its first sample, so a record that begins or ends at rest has no edge
// transient. Fixed point: each section output and state update is one wide accumulation with
// a single rounding; coefficients need >= 2 integer bits (|a1| < 2).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>

#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../detail/cx_math.hpp"

namespace ptp {

/// Parameters of ZeroPhaseLowpass (the ILC learning band).
struct ZeroPhaseLowpassParams {
  double cutoff_hz{0.0};          ///< band edge; 0 disables the filter (pass-through)
  double sample_rate_hz{1000.0};  ///< loop rate

  static constexpr const char* block = "ZeroPhaseLowpass";

  static constexpr const char* summary =
      "`ptp/paper1/zero_phase_lowpass.hpp`: zero-phase Butterworth low-pass over a stored record (the ILC's "
      "learning band).";
  static constexpr auto fields() noexcept {
    return std::tuple{field("cutoff_hz", &ZeroPhaseLowpassParams::cutoff_hz, "Hz",
                            "learning band edge, below sample_rate_hz / 2; 0 = pass-through")
                          .at_least(0),
                      field("sample_rate_hz", &ZeroPhaseLowpassParams::sample_rate_hz, "Hz", "loop rate")
                          .greater_than(0)
                          .at_most(1e7)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    const ErrorInfo e = check_fields(*this);
    if (is_ok(e.status) && !(cutoff_hz < 0.5 * sample_rate_hz))
      return field_error<ZeroPhaseLowpassParams>(Status::inconsistent, "cutoff_hz");  // above Nyquist
    return e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params designs new sections; the filter keeps no state between calls of apply().
template <Scalar T, std::size_t Sections>
class ZeroPhaseLowpass {
  static_assert(Sections >= 1, "ptp::ZeroPhaseLowpass: at least one section");

 public:
  using Params = ZeroPhaseLowpassParams;
  struct Section {
    T b0{}, b1{}, b2{}, a1{}, a2{};  // y = b0 x + s1; s1 = b1 x - a1 y + s2; s2 = b2 x - a2 y
  };

  /// Thread level only: validation and conversions in double.
  constexpr Status set_params(const Params& p) noexcept {
    const ErrorInfo e = p.check();
    if (is_error(e.status)) return diag_.reject(e);
    std::array<Section, Sections> sec{};
    const bool enabled = p.cutoff_hz > 0.0;
    constexpr double pi = 3.141592653589793;
    const double k = cx::tan(pi * p.cutoff_hz / p.sample_rate_hz);  // pre-warped
    for (std::size_t i = 0; enabled && i < Sections; ++i) {
      // Butterworth pole pair i of order 2S: q = 1 / (2 cos(theta_i))
      const double theta = pi * (2.0 * static_cast<double>(i) + 1.0) / (4.0 * static_cast<double>(Sections));
      const double q = 1.0 / (2.0 * cx::cos(theta));
      const double norm = 1.0 / (1.0 + k / q + k * k);
      const double b0 = k * k * norm;
      const double a1 = 2.0 * (k * k - 1.0) * norm, a2 = (1.0 - k / q + k * k) * norm;
      if (!cx::isfinite(b0) || !cx::isfinite(a1) || !cx::isfinite(a2) || !(b0 > 0.0) ||
          (scalar_traits<T>::is_fixed && cx::fabs(a1) >= to_double(scalar_traits<T>::max())))
        return diag_.reject(field_error<Params>(Status::out_of_range, "cutoff_hz"));  // no usable design
      sec[i] = {from_double<T>(b0), from_double<T>(2.0 * b0), from_double<T>(b0), from_double<T>(a1),
                from_double<T>(a2)};
    }
    enabled_ = enabled;
    sections_ = sec;
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] bool ready() const noexcept { return ready_; }
  [[nodiscard]] ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] bool enabled() const noexcept { return enabled_; }

  /// Filter n samples in place, forward then backward; `at(i)` returns a T& to sample i.
  template <class At>
  void apply(At&& at, std::size_t n) const noexcept {
    if (!enabled_ || n == 0) return;
    for (const Section& s : sections_) run(s, at, n, false);
    for (const Section& s : sections_) run(s, at, n, true);
  }
  template <std::size_t M>
  void apply(std::array<T, M>& x) const noexcept {
    apply([&x](std::size_t i) -> T& { return x[i]; }, M);
  }

 private:
  template <class At>
  static void run(const Section& c, At& at, std::size_t n, bool backward) noexcept {
    const auto idx = [n, backward](std::size_t i) { return backward ? n - 1 - i : i; };
    // steady state for a constant input equal to the first sample (DC gain is 1)
    const T u = at(idx(0));
    T s2 = (c.b2 - c.a2) * u;
    T s1 = (c.b1 - c.a1) * u + s2;
    for (std::size_t i = 0; i < n; ++i) {
      T& x = at(idx(i));
      Accumulator<T> y;
      y.mac(c.b0, x);
      y.add(s1);
      const T out = y.value();
      Accumulator<T> n1;
      n1.mac(c.b1, x);
      n1.mac(-c.a1, out);
      n1.add(s2);
      Accumulator<T> n2;
      n2.mac(c.b2, x);
      n2.mac(-c.a2, out);
      s1 = n1.value();
      s2 = n2.value();
      x = out;
    }
  }

  std::array<Section, Sections> sections_{};
  bool enabled_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
