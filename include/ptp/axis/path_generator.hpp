// SPDX-License-Identifier: MIT
// ptp/axis/path_generator.hpp — point-to-point references stepped on the target, in integer counts.
//
// PathGenerator<N> plans a move once (thread level: double math) and then gives the absolute
// reference x_r(k) for one sample per step() (interrupt: integer arithmetic only, no double, no
// division). It steps every point-to-point description of reference.hpp:
//   Poly5Move       eq. 20 of paper 1
//   MoveSequence    eq. 20 moves that may overlap (paper 1's cases 2 and 3)
//   LimitedMove     jerk-limited (seven phases) or trapezoidal
// Each is a chain of polynomial pieces in time of degree <= 5 (an overlap of quintics is a
// quintic): planning turns every piece into a segment of samples with its polynomial in the
// piece's normalised time u in [0, 1), coefficients in counts as 64-bit fixed point with as many
// fraction bits as the piece's size leaves (26 or more for a piece of 2^31 counts). A step
// evaluates the current segment by Horner's rule in 64 x 64-bit products (detail/wide_int.hpp), adds
// the segment's start and the origin (a ptp::Position) exactly, and advances u by its per-sample
// increment. Every sample is computed afresh from u: no error accumulates along the move.
//
// Accuracy: within 1e-6 counts of the double evaluation (reference.hpp, the same description)
// for moves of up to 2^31 counts (2.1 m at 1 nm counts) and 2^31 samples per piece; the tests
// check 0.01 count over a 1 m move at 1 nm counts. Before the move the path holds its start,
// after it its end: exactly start + distance.
//
// Cost per step: Poly5Move 5 wide products (a quintic), LimitedMove 3 (a cubic), holds none;
// the target tables have the instructions (docs/benchmarks.md).
//
// Interrupt: step(), restart(), the accessors. plan(): thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>

#include "../core/params.hpp"
#include "../core/status.hpp"
#include "../detail/wide_int.hpp"
#include "position.hpp"
#include "reference.hpp"

namespace ptp {

/// How a description in its own units becomes counts and samples.
struct SamplingParams {
  double counts_per_unit{1.0};  ///< sensor counts per the description's length unit (paper 1: 2e6 per m)
  double period{1e-3};          ///< the sample period, in the description's time unit (paper 1: s)

  static constexpr const char* block = "Sampling";

  static constexpr const char* summary =
      "`ptp/axis/path_generator.hpp`: how the reference generators sample a move description on the target.";
  static constexpr const char* reference_note =  // docs/blocks.md, under the table's title
      "How `PathGenerator` and `PeriodicGenerator` sample a move description.";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("counts_per_unit", &SamplingParams::counts_per_unit, "counts/unit",
              "sensor counts per the description's length unit")
            .greater_than(0)
            .at_most(1e15),
        field("period", &SamplingParams::period, "time unit", "sample period in the description's time unit")
            .greater_than(0)
            .at_most(1e9)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

namespace detail {
/// u in [0, 1) as Q0.64 (clamped: a double of 1 - 2^-60 rounds up to 2^64).
[[nodiscard]] inline std::uint64_t to_q64(double u) noexcept {
  if (!(u > 0.0)) return 0;
  const double v = u * 0x1p64;
  return v >= 0x1p64 ? ~std::uint64_t{0} : static_cast<std::uint64_t>(v);
}
}  // namespace detail

template <std::size_t N = 16>
class PathGenerator {
  static_assert(N >= 3, "ptp::PathGenerator: at least 3 segments (hold, move, hold)");

 public:
  static constexpr std::size_t capacity = N;
  static constexpr std::size_t max_degree = 5;

  PathGenerator() = default;

  /// eq. 20 from `origin` (where the description's 0 lies).
  Status plan(const Poly5Move& m, Position origin, const SamplingParams& s) noexcept {
    if (is_error(m.validate())) return report(Status::invalid_parameter, "PathGenerator::plan");
    Builder b(origin, s, 0.0);
    if (is_error(b.status)) return b.status;
    b.piece(m.start_time, m.end_time(), 0.0,
            {0.0, 0.0, 10.0 * m.distance, -15.0 * m.distance, 6.0 * m.distance});
    return finish(b, m.distance);
  }
  /// The superposition of the sequence's moves; its x0 is where the path starts, from origin.
  template <std::size_t M>
  Status plan(const MoveSequence<M>& seq, Position origin, const SamplingParams& s) noexcept {
    Builder b(origin, s, seq.start_position());
    if (is_error(b.status)) return b.status;
    // the breakpoints: every move's start and end, sorted
    std::array<double, 2 * M> t{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      t[n++] = seq.move(i).start_time;
      t[n++] = seq.move(i).end_time();
    }
    std::sort(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double a = t[i], bt = t[i + 1];
      if (!(bt > a)) continue;
      // on [a, b): the sum of the moves, each q(alpha + beta u) with q(v) = 10v^3 - 15v^4 + 6v^5
      double base = seq.start_position();
      std::array<double, max_degree> c{};
      for (std::size_t j = 0; j < seq.size(); ++j) {
        const Poly5Move& mv = seq.move(j);
        if (mv.end_time() <= a) {
          base += mv.distance;
          continue;
        }
        if (mv.start_time >= bt) continue;
        const double al = (a - mv.start_time) / mv.duration, be = (bt - a) / mv.duration;
        const std::array<double, 6> q{
            0.0, 0.0, 0.0, 10.0 * mv.distance, -15.0 * mv.distance, 6.0 * mv.distance};
        base += mv.at(a).x;
        // q(al + be u) - q(al) = sum_{i} q_i sum_{j >= 1} C(i, j) al^(i-j) be^j u^j
        for (std::size_t d = 3; d <= 5; ++d)
          for (std::size_t e = 1; e <= d; ++e)
            c[e - 1] += q[d] * binomial(d, e) * std::pow(al, static_cast<double>(d - e)) *
                        std::pow(be, static_cast<double>(e));
      }
      b.piece(a, bt, base - seq.start_position(), c);
    }
    double end = 0.0;
    for (std::size_t i = 0; i < seq.size(); ++i) end += seq.move(i).distance;
    return finish(b, seq.start_position() + end);
  }
  /// A jerk-limited (or trapezoidal) move from `origin`.
  Status plan(const LimitedMove& m, Position origin, const SamplingParams& s) noexcept {
    if (is_error(m.validate())) return report(Status::invalid_parameter, "PathGenerator::plan");
    Builder b(origin, s, 0.0);
    if (is_error(b.status)) return b.status;
    double t = m.start_time;
    for (const LimitedMove::Phase& p : m.phases()) {
      if (!(p.duration > 0.0)) continue;
      const double L = p.duration;
      b.piece(t, t + L, p.x0, {p.v0 * L, p.a0 * L * L / 2.0, p.jerk * L * L * L / 6.0, 0.0, 0.0});
      t += L;
    }
    return finish(b, m.distance);
  }

  /// x_r(k) for the next sample k; k advances. Interrupt.
  [[nodiscard]] Position step() noexcept {
    if (k_ >= cur_.k_end) [[unlikely]]
      next_segment();
    Displacement d = cur_.base;
    if (cur_.degree > 0) {
      std::int64_t acc = cur_.c[cur_.degree - 1];
      for (std::size_t i = cur_.degree - 1; i-- > 0;)
        acc = detail::mul_frac64(acc, u_) + cur_.c[i];  // Horner
      acc = detail::mul_frac64(acc, u_);
      d = d + Displacement::from_raw(detail::shift_round(acc, 32 - cur_.frac_bits));
    }
    u_ += cur_.du;
    ++k_;
    return origin_ + d;
  }
  /// From sample 0 again (the same path: a repetitive move). Interrupt.
  void restart() noexcept {
    k_ = 0;
    i_ = 0;
    cur_ = seg_[0];
    u_ = cur_.u0;
  }
  /// The sample the next step() gives.
  [[nodiscard]] std::int64_t sample() const noexcept { return k_; }
  /// The first sample of the final hold: from here on every step gives final_position().
  [[nodiscard]] std::int64_t end_sample() const noexcept { return count_ > 0 ? seg_[count_ - 1].k_start : 0; }
  [[nodiscard]] bool done() const noexcept { return k_ >= end_sample(); }
  [[nodiscard]] Position final_position() const noexcept {
    return count_ > 0 ? origin_ + seg_[count_ - 1].base : origin_;
  }
  [[nodiscard]] std::size_t segments() const noexcept { return count_; }

 private:
  struct Segment {
    std::int64_t k_start{0}, k_end{std::numeric_limits<std::int64_t>::max()};
    std::uint64_t u0{0}, du{0};                // u at k_start and per sample, Q0.64
    std::array<std::int64_t, max_degree> c{};  // c_1 ... c_degree, counts 2^frac_bits
    Displacement base{};                       // the value at u = 0, from the origin
    std::size_t degree{0};
    int frac_bits{32};
  };
  // the pieces of a plan, in double, before they become segments
  struct Builder {
    Builder(Position o, const SamplingParams& s, double start) noexcept : origin(o), smp(s), x_start(start) {
      const ErrorInfo e = s.check();
      status = is_error(e.status) ? report(e) : Status::ok;
    }
    void piece(double a, double b, double base, const std::array<double, max_degree>& c) noexcept {
      if (n < pieces.size()) pieces[n] = {a, b, base, c};
      ++n;
    }
    struct Piece {
      double a, b, base;
      std::array<double, max_degree> c;
    };
    Position origin;
    SamplingParams smp;
    double x_start;
    std::array<Piece, N> pieces{};
    std::size_t n{0};
    Status status{Status::ok};
  };

  static constexpr double binomial(std::size_t n, std::size_t k) noexcept {
    double r = 1.0;
    for (std::size_t i = 1; i <= k; ++i) r = r * static_cast<double>(n - k + i) / static_cast<double>(i);
    return r;
  }

  // The segments from the pieces: a hold at the start, each piece that holds a sample, a hold
  // at the end. Nothing changes unless the plan is accepted.
  Status finish(const Builder& b, double end) noexcept {
    constexpr double lim = 2147483647.0;  // counts from the origin: a Displacement holds 2^31
    const double T = b.smp.period, cpu = b.smp.counts_per_unit;
    if (b.n + 2 > N) return report(Status::buffer_full, "PathGenerator::plan");
    std::array<Segment, N> seg{};
    std::size_t count = 0;
    const auto first_sample = [T](double t) {  // the first k with k T >= t (k >= 0)
      const double k = std::ceil(t / T);
      return k <= 0.0 ? std::int64_t{0} : static_cast<std::int64_t>(k);
    };
    const auto fits = [](double x) { return std::isfinite(x) && std::fabs(x) < lim; };
    if (!fits(b.x_start * cpu) || !fits(end * cpu))
      return report(Status::out_of_range, "PathGenerator::plan");
    seg[count++].base = Displacement::from_double(b.x_start * cpu);
    for (std::size_t i = 0; i < b.n; ++i) {
      const auto& p = b.pieces[i];
      const double ks = std::ceil(p.a / T), ke = std::ceil(p.b / T);
      if (!(std::fabs(ke) < 4e18) || !(std::fabs(ks) < 4e18))
        return report(Status::out_of_range, "PathGenerator::plan");
      Segment s;
      s.k_start = first_sample(p.a);
      s.k_end = first_sample(p.b);
      if (s.k_end <= s.k_start) continue;  // no sample inside
      const double len = p.b - p.a;
      s.u0 = detail::to_q64((static_cast<double>(s.k_start) * T - p.a) / len);
      s.du = detail::to_q64(T / len);
      double bound = 0.0;
      for (std::size_t j = 0; j < max_degree; ++j) {
        if (!std::isfinite(p.c[j] * cpu)) return report(Status::out_of_range, "PathGenerator::plan");
        bound += std::fabs(p.c[j] * cpu);
        if (p.c[j] != 0.0) s.degree = j + 1;
      }
      if (!fits((p.base + b.x_start) * cpu) || !(bound < 0x1p60))
        return report(Status::out_of_range, "PathGenerator::plan");
      // as many fraction bits as the sum of |c| leaves below 2^62
      int f = 62;
      double m = bound;
      while (m >= 1.0 && f > 0) m *= 0.5, --f;
      s.frac_bits = f;
      for (std::size_t j = 0; j < s.degree; ++j)
        s.c[j] = static_cast<std::int64_t>(std::nearbyint(std::ldexp(p.c[j] * cpu, f)));
      s.base = Displacement::from_double((p.base + b.x_start) * cpu);
      seg[count - 1].k_end = s.k_start;  // the segment before ends where this one starts
      seg[count++] = s;
    }
    // the end: from the first sample at or after the last piece's end
    const std::int64_t k_final = b.n > 0 ? first_sample(b.pieces[b.n - 1].b) : 0;
    Segment hold;
    hold.k_start = std::max(k_final, seg[count - 1].k_start);
    hold.base = Displacement::from_double(end * cpu);
    if (hold.k_start == seg[count - 1].k_start) {
      seg[count - 1] = hold;  // what precedes holds no sample: the end replaces it
    } else {
      seg[count - 1].k_end = hold.k_start;
      seg[count++] = hold;
    }
    seg_ = seg;
    count_ = count;
    origin_ = b.origin;
    restart();
    return Status::ok;
  }
  void next_segment() noexcept {
    while (i_ + 1 < count_ && k_ >= seg_[i_].k_end) ++i_;
    cur_ = seg_[i_];
    u_ = cur_.u0;
  }

  std::array<Segment, N> seg_{};
  Segment cur_{};  // the current segment's copy: the step reads only members
  std::size_t count_{0}, i_{0};
  std::int64_t k_{0};
  std::uint64_t u_{0};
  Position origin_{};
};

}  // namespace ptp
