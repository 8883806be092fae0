// SPDX-License-Identifier: MIT
// ptp/paper1/ripple_feedforward.hpp — position-scheduled feedforward for a motor's thrust ripple.
//
// RippleFeedforward<T, M, Lead>:
//   v(k) = g_a(x) (x_r(j+1) - 2 x_r(j) + x_r(j-1)) + g_v(x) (x_r(j) - x_r(j-1)),
//   j = k + Lead, x = x_r(j)
//   g_a, g_v: tables of M points over one pitch p (point i at origin + i p / M), periodic,
//   interpolated linearly. The differences are the queue's increments; the phase of x in the
//   pitch is kept in integer counts (x - origin modulo p, advanced by the exact difference of
//   the reference's positions each sample): the same table point at the origin and 1 m away.
//
// Extension beyond paper 1 (docs/design_notes.md). A linear motor's thrust per ampere varies with
// the position over its magnet pitch (force ripple: F = F_cmd (1 + r(x))). A feedforward learned
// at one place of the travel is then a few per cent wrong at another, and a look-ahead FIR on
// the reference cannot know where it is. The force a move needs is mostly m a + b v, so the
// correction is a position-dependent gain on the reference's second difference and difference.
// design::RippleFit fits both tables from cycles learned at several places of the travel.
//
// Cost: a 64-bit difference and compare for the phase, its conversion to table points (two
// 32-bit products, shared by both tables), an AND (M is a power of two) for the period, two
// interpolations, two products. The points per count are held to 32 fraction bits: a pitch of
// more than one count per table point (and at most 2^22), the phase to 1 part in 1000 of a point.
// The first step after reset() or set_params takes the phase modulo the pitch once (a 64-bit
// division). Fixed point: the products sum in the wide accumulator and round once.
//
// Interrupt: step(), reset(), the accessors. set_params: thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>
#include <cstdint>

#include "../axis/position.hpp"
#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../detail/wide_int.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of RippleFeedforward<T, M>. Units: pos and cmd as the loop's; positions on the
/// pitch in sensor counts; time in samples.
template <std::size_t M>
struct RippleFeedforwardParams {
  double pitch_counts{0.0};            ///< the ripple's period, counts (a linear motor's magnet pitch)
  double origin_counts{0.0};           ///< the position of table point 0, counts (modulo 2^32)
  std::array<double, M> accel_gain{};  ///< g_a at origin + i pitch / M, cmd per pos/sample^2
  std::array<double, M> rate_gain{};   ///< g_v at the same points, cmd per pos/sample

  static constexpr const char* block = "RippleFeedforward";

  static constexpr const char* summary =
      "`ptp/paper1/ripple_feedforward.hpp`: position-scheduled feedforward for a motor's thrust ripple.";
  static constexpr const char* reference_args = "<M>";  // docs/blocks.md's table title
  static constexpr const char* reference_note =         // docs/blocks.md, under the table's title
      "`M` points of `RippleFeedforward<T, M, Lead>` over one pitch.";
  static constexpr auto fields() noexcept {
    return std::tuple{field("pitch_counts", &RippleFeedforwardParams::pitch_counts, "counts",
                            "period of the ripple (magnet pitch)")
                          .at_least(1)
                          .less_than(2147483648.0),
                      field("origin_counts", &RippleFeedforwardParams::origin_counts, "counts",
                            "position of table point 0 (modulo 2^32 counts)")
                          .greater_than(-4.6e18)
                          .less_than(4.6e18),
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

/// set_params replaces the tables and restarts the phase; the block keeps the phase and its
/// last output.
template <Scalar T, std::size_t M, std::size_t Lead = 1>
class RippleFeedforward {
  static_assert(M >= 2 && (M & (M - 1)) == 0, "ptp::RippleFeedforward: M must be a power of two >= 2");
  static_assert(M <= (std::size_t{1} << 16), "ptp::RippleFeedforward: at most 65536 points");
  static_assert(Lead <= 64, "ptp::RippleFeedforward: a look-ahead of at most 64 samples");

 public:
  using Params = RippleFeedforwardParams<M>;
  static constexpr std::size_t points = M;
  static constexpr std::size_t lead = Lead;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    std::array<T, M + 1> a{}, v{};  ///< g_a and g_v at the points, the first repeated at M
    std::uint32_t to_points{0};     ///< table points per count, Q0.32
    std::int64_t pitch{0};          ///< the pitch, counts in Q32.32
    Position origin{};              ///< where the table's point 0 is
  };
  using Coefficients = CoefficientSet<Values>;

  RippleFeedforward() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status)) e = check_representable<T, Params>("accel_gain", p.accel_gain);
    if (is_ok(e.status)) e = check_representable<T, Params>("rate_gain", p.rate_gain);
    if (is_error(e.status)) return diag_.reject(e);
    // table points per count in 2^-32: below 2^32 (more than one count per point) and at least
    // 2^10 (the phase to 1 part in 1000 of a point or better)
    const double per_count = static_cast<double>(M) / p.pitch_counts * 0x1p32;
    if (!(per_count < 4294967295.0) || !(per_count >= 1024.0))
      return diag_.reject(field_error<Params>(Status::out_of_range, "pitch_counts"));
    const auto to_points = static_cast<std::uint32_t>(detail::round_nonneg(per_count));
    for (std::size_t i = 0; i < M; ++i) {
      a_[i] = from_double<T>(p.accel_gain[i]);
      v_[i] = from_double<T>(p.rate_gain[i]);
    }
    a_[M] = a_[0];  // the period's wrap: the last interval interpolates towards point 0
    v_[M] = v_[0];
    to_points_ = to_points;
    pitch_ = Displacement::from_double(p.pitch_counts).raw();
    origin_ = Position::from_double(p.origin_counts);
    primed_ = false;
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  /// The phase is taken again from the next step's position.
  constexpr void reset() noexcept {
    out_ = T{};
    primed_ = false;
  }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    return detail::stamp(Values{a_, v_, to_points_, pitch_, origin_}, ready_);
  }
  /// Switch to `c` between two samples, O(M). The block has no dynamic state: the next output is
  /// the new tables' (zero at rest: the increments are). The phase is kept when the pitch and
  /// origin are the same, otherwise taken again from the next position (one 64-bit modulo).
  /// Status::not_ready for a set no configured block produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "RippleFeedforward::adopt");
    const Values& k = c.data();
    if (k.pitch != pitch_ || k.origin != origin_) primed_ = false;
    a_ = k.a;
    v_ = k.v;
    to_points_ = k.to_points;
    pitch_ = k.pitch;
    origin_ = k.origin;
    ready_ = true;
    return Status::ok;
  }

  /// The feedforward from the queue: the increments d(k + Lead) and d(k + Lead + 1), and the
  /// phase of x_r(k + Lead). Interrupt.
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    static_assert(Q::future >= Lead + 1,
                  "ptp::RippleFeedforward: the queue needs Future >= Lead + 1 (d(k + Lead + 1))");
    static_assert(Q::past + Lead >= 2,
                  "ptp::RippleFeedforward: the queue needs Past + Lead >= 2 (x_r(k + Lead - 1))");
    constexpr int j = static_cast<int>(Lead);
    const T d1 = q.increment(j);
    const T d2 = q.increment(j + 1) - d1;
    const Phase ph = phase(advance(q.position(Lead)));  // one phase for both tables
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
  /// g_a and g_v at position x (what the step applies there). Thread level.
  [[nodiscard]] T accel_gain_at(Position x) const noexcept { return at(a_, phase(modulo(x - origin_))); }
  [[nodiscard]] T rate_gain_at(Position x) const noexcept { return at(v_, phase(modulo(x - origin_))); }

 private:
  struct Phase {
    std::size_t k;  // table point below x, modulo M
    T frac;         // the fraction beyond it, in [0, 1)
  };
  // d modulo the pitch, in [0, pitch): a 64-bit division (first step, jumps)
  [[nodiscard]] constexpr std::int64_t modulo(Displacement d) const noexcept {
    const std::int64_t r = d.raw() % pitch_;
    return r < 0 ? r + pitch_ : r;
  }
  // the phase of x in counts: advanced by the exact difference from the last position (one
  // correction by the pitch; a jump beyond it takes the phase afresh, modulo the pitch)
  constexpr std::int64_t advance(Position x) noexcept {
    if (!primed_) [[unlikely]] {
      phase_ = modulo(x - origin_);
      primed_ = true;
    } else {
      // modulo 2^64 (defined): a jump of 2^31 counts, as ambiguous as the positions, may wrap
      std::int64_t u = Displacement::wrap(static_cast<std::uint64_t>(phase_) +
                                          static_cast<std::uint64_t>((x - last_).raw()));
      if (u >= pitch_)
        u -= pitch_;
      else if (u < 0)
        u += pitch_;
      if (u >= pitch_ || u < 0) [[unlikely]]
        u = modulo(x - origin_);
      phase_ = u;
    }
    last_ = x;
    return phase_;
  }
  // the phase in table points, in integers: counts (Q32.32, in [0, pitch)) times the points per
  // count (Q0.32) is Q32.32 points below M: the point below modulo M and the fraction beyond,
  // converted to T (which holds any fraction in [0, 1))
  [[nodiscard]] constexpr Phase phase(std::int64_t counts) const noexcept {
    const auto c = static_cast<std::uint64_t>(counts);
    const std::uint64_t u = detail::mul_u32(static_cast<std::uint32_t>(c >> 32), to_points_) +
                            detail::mul_hi_u32(static_cast<std::uint32_t>(c), to_points_);
    const auto i = static_cast<std::uint32_t>(u >> 32);
    const auto f32 = static_cast<std::uint32_t>(u);
    T frac{};
    if constexpr (scalar_traits<T>::is_fixed)
      frac = T::from_raw(static_cast<typename T::storage_type>(f32 >> (32 - T::frac_bits)));
    else
      frac = static_cast<T>(f32) * static_cast<T>(0x1p-32);
    return {i & static_cast<std::uint32_t>(M - 1), frac};
  }
  [[nodiscard]] static T at(const std::array<T, M + 1>& g, const Phase& ph) noexcept {
    return g[ph.k] + scalar_traits<T>::mul_fraction(g[ph.k + 1] - g[ph.k], ph.frac);
  }

  std::array<T, M + 1> a_{}, v_{};
  std::uint32_t to_points_{0};  // table points per count, Q0.32
  std::int64_t pitch_{std::int64_t{1} << 32}, phase_{0};
  Position origin_{}, last_{};
  T out_{};
  bool primed_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
