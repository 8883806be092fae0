// SPDX-License-Identifier: MIT
// ptp/paper1/friction_feedforward.hpp — Coulomb friction feedforward for a velocity-command drive.
//
// FrictionFeedforward<T, Lead>:
//   s(k) = sat((x_r(j) - x_r(j-1)) / band),  j = k + Lead    a smooth sign of the reference's rate
//   l(k) = a l(k-1) + (1 - a) s(k)                            what the drive's integrator carries
//   v(k) = c (s(k) - l(k))
//
// Extension beyond paper 1 (docs/design_notes.md). Sliding friction is a force of constant size
// against the motion: F_c sign(v). A FIR on the reference is linear in it, so a FIR fitted to one
// move learns friction as part of its velocity and inertia terms, and a faster or longer move then
// gets too much of it (the stage overshoots and sticks, then waits for the drive's integrator).
// In a velocity-command drive with a PI (F = kv (e_v + kvi integral(e_v))), a force step F_c
// needs the command (F_c / kv) s / (s + kvi): the step, minus what the drive's integrator takes
// over. With a = exp(-kvi T), s - l is that high-pass (a = 1: a P-only drive, the plain step).
// Fit c together with the FIR on moves of two speeds: the sign term is the one that does not
// grow with the speed.
//
// Cost: a difference, one product and a clamp, a one-pole update, one product. Fixed point: |s|
// <= 1 and |l| <= 1 (the (1 - a) normalisation), so |v| <= 2 |c|; every operation saturates.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>
#include <tuple>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of FrictionFeedforward. Units: pos and cmd as the loop's; time in samples.
struct FrictionFeedforwardParams {
  double pole{1.0};       ///< a = exp(-kvi T), dimensionless (1: a drive without an integrator)
  double gain{0.0};       ///< c, cmd: the command for the friction force (at most F_c / kv; fitted)
  double rate_band{1.0};  ///< pos/sample: the reference rate at which the sign is full

  static constexpr const char* block = "FrictionFeedforward";

  static constexpr const char* summary =
      "`ptp/paper1/friction_feedforward.hpp`: Coulomb friction feedforward for a velocity-command drive.";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("pole", &FrictionFeedforwardParams::pole, "", "pole a = exp(-kvi T) of the drive's integrator")
            .at_least(0)
            .at_most(1),
        field("gain", &FrictionFeedforwardParams::gain, "cmd", "command for the friction force (fitted)")
            .at_least(-max_coefficient)
            .at_most(max_coefficient),
        field("rate_band", &FrictionFeedforwardParams::rate_band, "pos/sample",
              "reference rate of the full sign (a smooth sign below it)")
            .greater_than(0)
            .at_most(max_signal)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params changes the coefficients and keeps the state (s, l).
template <Scalar T, std::size_t Lead = 1>
class FrictionFeedforward {
  static_assert(Lead <= 64, "ptp::FrictionFeedforward: a look-ahead of at most 64 samples");

 public:
  using Params = FrictionFeedforwardParams;
  static constexpr std::size_t lead = Lead;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T a{};         ///< pole of the drive's integrator
    T b{};         ///< 1 - pole
    T c{};         ///< gain, cmd
    T per_rate{};  ///< 1 / rate_band, sample/pos
  };
  using Coefficients = CoefficientSet<Values>;

  FrictionFeedforward() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(
          std::array<Converted, 3>{{{"pole", p.pole}, {"gain", p.gain}, {"rate_band", 1.0 / p.rate_band}}});
    if (is_error(e.status)) return diag_.reject(e);
    k_.a = from_double<T>(p.pole);
    k_.b = from_double<T>(1.0 - p.pole);
    k_.c = from_double<T>(p.gain);
    k_.per_rate = from_double<T>(1.0 / p.rate_band);
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { s_ = l_ = T{}; }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(1). Keeps the sign s and the integrator's share l: the
  /// next output is c' (s - l) with the new pole and band, a change of (c' - c)(s - l), zero at
  /// rest once l has followed s. Status::not_ready for a set no configured block produced
  /// (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "FrictionFeedforward::adopt");
  }

  /// Advance with the reference's increment x_r(k + Lead) - x_r(k + Lead - 1); returns v(k).
  [[nodiscard]] T step_increment(T dx) noexcept {
    s_ = sat_unit(dx * k_.per_rate);
    Accumulator<T> acc = Accumulator<T>::of(k_.a, l_);
    acc.mac(k_.b, s_);
    l_ = acc.value();
    return output();
  }
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::future >= Lead,
                  "ptp::FrictionFeedforward: the queue needs Future >= Lead (d(k + Lead))");
    static_assert(Q::past + Lead >= 2,
                  "ptp::FrictionFeedforward: the queue needs Past + Lead >= 2 (x_r(k + Lead - 1))");
    return step_increment(q.increment(static_cast<int>(Lead)));
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(*in.queue);
  }
  /// The smooth sign s and the integrator's share l of the last step.
  [[nodiscard]] T sign() const noexcept { return s_; }
  [[nodiscard]] T state() const noexcept { return l_; }
  /// The output of the last step, recomputed from the stored state (after set_params with the
  /// new gain).
  [[nodiscard]] T output() const noexcept { return k_.c * (s_ - l_); }

 private:
  Values k_{};
  T s_{}, l_{};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
