// SPDX-License-Identifier: MIT
// ptp/ripple_feedforward.hpp — position-scheduled feedforward for a motor's thrust ripple.
//
// RippleFeedforward<T, M, Lead>:
//   v(k) = g_a(x) (x_r(j+1) - 2 x_r(j) + x_r(j-1)) + g_v(x) (x_r(j) - x_r(j-1)),
//   j = k + Lead, x = x_r(j)
//   g_a, g_v: tables of M points over one pitch p (point i at origin + i p / M), periodic,
//   interpolated linearly.
//
// Extension beyond paper 1 (docs/design_notes.md). A linear motor's thrust per ampere varies with
// the position over its magnet pitch (force ripple: F = F_cmd (1 + r(x))). A feedforward learned
// at one place of the travel is then a few per cent wrong at another, and a look-ahead FIR on
// the reference cannot know where it is. The force a move needs is mostly m a + b v, so the
// correction is a position-dependent gain on the reference's second difference and difference.
// design::RippleFit fits both tables from cycles learned at several places of the travel.
//
// Cost: one product and a floor for the phase (shared by both tables), an AND (M is a power of
// two) for the period, two interpolations, two products. Fixed point: the phase saturates (it
// never wraps), the products sum in the wide accumulator and round once; the positions are the
// loop's, so a Q15.16 table covers the +-32768 position units that Q15.16 holds.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>
#include <cstdint>

#include "params.hpp"
#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of RippleFeedforward<T, M>. Units: pos and cmd as the loop's; time in samples.
template <std::size_t M>
struct RippleFeedforwardParams {
  double pitch{0.0};                   ///< the ripple's period, pos (a linear motor's magnet pitch)
  double origin{0.0};                  ///< the position of table point 0, pos
  std::array<double, M> accel_gain{};  ///< g_a at origin + i pitch / M, cmd per pos/sample^2
  std::array<double, M> rate_gain{};   ///< g_v at the same points, cmd per pos/sample

  static constexpr const char* block = "RippleFeedforward";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("pitch", &RippleFeedforwardParams::pitch, "pos", "period of the ripple (magnet pitch)")
            .greater_than(0)
            .at_most(max_signal),
        field("origin", &RippleFeedforwardParams::origin, "pos", "position of table point 0")
            .at_least(-max_signal)
            .at_most(max_signal),
        field("accel_gain", &RippleFeedforwardParams::accel_gain, "cmd/(pos/sample^2)",
              "gain on the reference's second difference at origin + i pitch / M")
            .at_least(-max_coefficient)
            .at_most(max_coefficient),
        field("rate_gain", &RippleFeedforwardParams::rate_gain, "cmd/(pos/sample)",
              "gain on the reference's difference at origin + i pitch / M")
            .at_least(-max_coefficient)
            .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params replaces the tables; the block keeps no state but its last output.
template <Scalar T, std::size_t M, std::size_t Lead = 1>
class RippleFeedforward {
  static_assert(M >= 2 && (M & (M - 1)) == 0, "ptp::RippleFeedforward: M must be a power of two >= 2");
  static_assert(M <= (std::size_t{1} << 16), "ptp::RippleFeedforward: at most 65536 points");
  static_assert(Lead <= 64, "ptp::RippleFeedforward: a look-ahead of at most 64 samples");

 public:
  using Params = RippleFeedforwardParams<M>;
  static constexpr std::size_t points = M;
  static constexpr std::size_t lead = Lead;

  RippleFeedforward() = default;
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status)) e = check_representable<T, Params>("accel_gain", p.accel_gain);
    if (is_ok(e.status)) e = check_representable<T, Params>("rate_gain", p.rate_gain);
    if (is_ok(e.status))
      e = check_representable<T, Params>(
          std::array<Converted, 2>{{{"pitch", static_cast<double>(M) / p.pitch}, {"origin", p.origin}}});
    if (is_error(e.status)) return diag_.reject(e);
    for (std::size_t i = 0; i < M; ++i) {
      a_[i] = from_double<T>(p.accel_gain[i]);
      v_[i] = from_double<T>(p.rate_gain[i]);
    }
    a_[M] = a_[0];  // the period's wrap: the last interval interpolates towards point 0
    v_[M] = v_[0];
    per_pos_ = from_double<T>(static_cast<double>(M) / p.pitch);
    origin_ = from_double<T>(p.origin);
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr const ErrorInfo& last_error() const noexcept { return diag_.last_error(); }
  constexpr void reset() noexcept { out_ = T{}; }

  /// The feedforward from the window: x_r(k + Lead - 1), x_r(k + Lead) and x_r(k + Lead + 1).
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::future >= Lead + 1, "ptp::RippleFeedforward: the queue needs Lead + 1 future samples");
    static_assert(Q::past + Lead >= 2, "ptp::RippleFeedforward: the queue needs x_r(k + Lead - 1)");
    constexpr int j = static_cast<int>(Lead);
    const T x = q.at(j);
    const T d1 = x - q.at(j - 1);
    const T d2 = (q.at(j + 1) - x) - d1;
    const Phase ph = phase(x);  // one phase for both tables
    Accumulator<T> acc = Accumulator<T>::of(at(a_, ph), d2);
    acc.mac(at(v_, ph), d1);
    out_ = acc.value();
    return out_;
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(*in.queue);
  }
  /// The output of the last step (for logging a block's share of the command).
  [[nodiscard]] T output() const noexcept { return out_; }
  /// g_a and g_v at position x (what the step applies there).
  [[nodiscard]] T accel_gain_at(T x) const noexcept { return at(a_, phase(x)); }
  [[nodiscard]] T rate_gain_at(T x) const noexcept { return at(v_, phase(x)); }

 private:
  struct Phase {
    std::size_t k;  // table point below x, modulo M
    T frac;         // the fraction beyond it, in [0, 1)
  };
  // x in table points: its floor taken modulo M and the fraction beyond.
  [[nodiscard]] Phase phase(T x) const noexcept {
    T u = (x - origin_) * per_pos_;
    std::int32_t i = 0;
    T frac{};
    if constexpr (scalar_traits<T>::is_fixed) {
      // the raw value shifted right floors negative phases too; the fraction bits are >= 0
      const index_split<T> s = scalar_traits<T>::split_nonneg(u);
      i = s.index;
      frac = s.frac;
    } else {
      // the queue bounds its samples, not this product: beyond 2^30 points (far below float's
      // resolution of a point anyway) the phase is taken as 0, so the conversion is defined
      if (!(abs(u) < static_cast<T>(1 << 30))) u = T{};
      i = static_cast<std::int32_t>(u);  // towards zero: one less below zero gives the floor
      if (u < static_cast<T>(i)) --i;
      frac = u - static_cast<T>(i);
    }
    return {static_cast<std::uint32_t>(i) & static_cast<std::uint32_t>(M - 1), frac};
  }
  [[nodiscard]] static T at(const std::array<T, M + 1>& g, const Phase& ph) noexcept {
    return g[ph.k] + scalar_traits<T>::mul_fraction(g[ph.k + 1] - g[ph.k], ph.frac);
  }

  std::array<T, M + 1> a_{}, v_{};
  T per_pos_{}, origin_{}, out_{};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
