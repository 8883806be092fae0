// SPDX-License-Identifier: MIT
// ptp/paper1/sliding_mode.hpp — saturated sliding-mode term of paper 1, eqs. 17-18.
//
//   p   = de + lambda e                                                             (eq. 17)
//   v_s = f_max sat(p / delta),  sat(y) = sign(y) min(|y|, 1)                       (eq. 18)
//
// Per-sample reading (docs/design_notes.md): e in position units, de = e(k) - e(k-1) in position units
// per sample, lambda per sample (paper: 1), delta in position units (paper: 4 um = 8 counts).
// The error's backward difference differences the reference exactly like the measurement
// (de = dx_r - dx): the analytic dx_r is skewed by a T / 2 and keeps the SMC saturated. The
// error comes from the loop, formed in integers (LoopInput::error): the block never sees where
// the axis is.
// Inside the boundary layer the term is a PD with gains f_max lambda / delta and
// f_max / delta (App. B, eq. B-7); keep f_max lambda / delta moderate (~200 1/s in SI) or
// the lightly damped mode, the one-sample delay and stick-slip make it limit-cycle.
// f_max / delta is computed once in set_params: step() has no division, and inside the layer the
// term is one product, s (f_max / delta).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of SlidingMode, read per sample (docs/design_notes.md). Units: pos and cmd as the
/// loop's position and command units; time in samples.
struct SlidingModeParams {
  double lambda_per_sample{1.0};  ///< lambda of eq. 17 (paper: 1)
  double delta{8.0};              ///< boundary layer delta, pos (paper: 4 um = 8 counts)
  double f_max{0.0};              ///< f_max of eq. 18, cmd

  static constexpr const char* block = "SlidingMode";

  static constexpr const char* summary =
      "`ptp/paper1/sliding_mode.hpp`: the saturated sliding-mode term (paper 1, eqs. 17-18).";
  static constexpr auto fields() noexcept {
    return std::tuple{field("lambda_per_sample", &SlidingModeParams::lambda_per_sample, "1/sample",
                            "surface slope lambda (eq. 17)")
                          .greater_than(0)
                          .at_most(max_coefficient),
                      field("delta", &SlidingModeParams::delta, "pos", "boundary layer delta (eq. 18)")
                          .greater_than(0)
                          .at_most(max_signal),
                      field("f_max", &SlidingModeParams::f_max, "cmd", "term amplitude f_max (eq. 18)")
                          .at_least(0)
                          .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params changes only the gains; the stored previous sample is kept (no jump in de).
template <Scalar T>
class SlidingMode {
 public:
  using Params = SlidingModeParams;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T lambda{};  ///< lambda, per sample
    T delta{};   ///< boundary layer, pos
    T slope{};   ///< f_max / delta, cmd per pos
    T f_max{};   ///< cmd
  };
  using Coefficients = CoefficientSet<Values>;

  SlidingMode() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 4>{{{"lambda_per_sample", p.lambda_per_sample},
                                                                   {"delta", p.delta},
                                                                   {"delta", p.f_max / p.delta},
                                                                   {"f_max", p.f_max}}});
    if (is_error(e.status)) return diag_.reject(e);
    k_.lambda = from_double<T>(p.lambda_per_sample);
    k_.delta = from_double<T>(p.delta);
    k_.slope = from_double<T>(p.f_max / p.delta);
    k_.f_max = from_double<T>(p.f_max);
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  /// Forget the previous sample: the next step's difference is taken as zero.
  constexpr void reset() noexcept {
    primed_ = false;
    surface_ = T{};
  }
  /// After a sensor outage: restart the difference (PositionLoop::step_guarded calls this).
  void resync() noexcept { primed_ = false; }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(1). Keeps the previous sample and the surface, so the
  /// next difference is a true one (copying a staged block would reset it: a step of de = 0).
  /// The term follows eq. 18 with the new gains from the next sample on. Status::not_ready for a
  /// set no configured block produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "SlidingMode::adopt");
  }

  /// One sample from the error e = x_r - x. Interrupt.
  [[nodiscard]] T step(T e) noexcept {
    if (!primed_) [[unlikely]] {  // the first sample (or the first after an outage): de = 0
      e_prev_ = e;
      primed_ = true;
    }
    const T de = e - e_prev_;  // the error's difference, one stored value
    e_prev_ = e;
    const T s = de + k_.lambda * e;  // eq. 17
    surface_ = s;
    return term(s);  // eq. 18
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(in.error);
  }
  [[nodiscard]] T surface() const noexcept { return surface_; }
  /// The output of the last step (for logging a block's share of the command), recomputed from
  /// the stored surface: the step stores one value, not two. After set_params it applies the new
  /// gains to the last surface.
  [[nodiscard]] T output() const noexcept { return term(surface_); }

 private:
  // eq. 18: f_max sat(s / delta). Outside the layer (|s| >= delta) the term is +-f_max with no
  // product; inside it is s (f_max / delta): one product, rounded once
  PTP_CLANG_INLINE [[nodiscard]] T term(T s) const noexcept {
    if (!(abs(s) < k_.delta)) return s > T{} ? k_.f_max : -k_.f_max;  // NaN: -f_max, as sat() clamps it to -1
    return s * k_.slope;
  }

  Values k_{};
  T e_prev_{}, surface_{};
  bool primed_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
