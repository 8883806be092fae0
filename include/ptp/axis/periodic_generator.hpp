// SPDX-License-Identifier: MIT
// ptp/axis/periodic_generator.hpp — sine and triangle references stepped on the target, in counts.
//
// PeriodicGenerator plans a Sine or a Triangle (reference.hpp) once (thread level: double math)
// and gives the absolute reference x_r(k) for one sample per step() (interrupt: integer
// arithmetic only, no double). The phase is a 64-bit fraction of a period advanced by an exact
// integer increment each sample (a phase accumulator: it never drifts from the sample count);
// the shape is evaluated afresh each sample in 64-bit fixed point:
//   Triangle  1 - 4 |u - 1/2| shifted by a quarter: exact in the phase, one wide product (x A)
//   Sine      the quadrant from the phase's top bits, then sin or cos of at most pi/4 by their
//             Taylor series to degree 13 or 14 (truncation below 2e-14), about ten wide products
// x_r = origin + (offset + A shape) in counts: the amplitude and offset up to 2^31 counts.
//
// Accuracy: the phase increment is rounded to 2^-64 of a period; against the double evaluation
// the error grows by at most 2^-65 of a period per sample (5e-5 counts on a 0.5 m amplitude at
// 1 nm counts after 10^6 samples) plus about 1e-13 of the amplitude from the series and the
// roundings: the tests check 0.01 count on a 0.5 m amplitude at 1 nm counts.
//
// Interrupt: step(), restart(), the accessors. plan(): thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstdint>

#include "../core/status.hpp"
#include "../detail/wide_int.hpp"
#include "path_generator.hpp"
#include "position.hpp"
#include "reference.hpp"

namespace ptp {

class PeriodicGenerator {
 public:
  enum class Shape : std::uint8_t { sine, triangle };

  PeriodicGenerator() = default;

  /// x = origin + (offset + amplitude sin(2 pi f t + phase)) counts_per_unit, t = k period.
  Status plan(const Sine& w, Position origin, const SamplingParams& s) noexcept {
    if (is_error(w.validate())) return report(Status::invalid_parameter, "PeriodicGenerator::plan");
    // the phase in turns: phase / 2 pi, in [0, 1)
    double turns = w.phase / 6.283185307179586;
    turns -= std::floor(turns);
    return finish(Shape::sine, w.amplitude, w.offset, w.frequency * s.period, turns, origin, s);
  }
  /// The triangle of reference.hpp: offset - amplitude at phase 0, offset + amplitude half a period on.
  Status plan(const Triangle& w, Position origin, const SamplingParams& s) noexcept {
    if (is_error(w.validate())) return report(Status::invalid_parameter, "PeriodicGenerator::plan");
    double turns = w.phase;
    turns -= std::floor(turns);
    return finish(Shape::triangle, w.amplitude, w.offset, s.period / w.period, turns, origin, s);
  }

  /// x_r(k) for the next sample k; k advances. Interrupt.
  [[nodiscard]] Position step() noexcept {
    const std::uint64_t p = phase_;
    phase_ += dphase_;
    ++k_;
    const std::int64_t v = shape_ == Shape::sine ? sine_q62(p) : triangle_q62(p);
    return center_ + Displacement::from_raw(detail::mul_q62(amplitude_, v));
  }
  /// From sample 0 again. Interrupt.
  void restart() noexcept {
    phase_ = phase0_;
    k_ = 0;
  }
  [[nodiscard]] std::int64_t sample() const noexcept { return k_; }

  /// sin(2 pi p / 2^64) as Q2.62, for the tests.
  [[nodiscard]] static constexpr std::int64_t sine_q62(std::uint64_t p) noexcept {
    const auto quadrant = static_cast<unsigned>(p >> 62);
    const std::uint64_t y = p << 2;  // the position in the quadrant, Q0.64
    // sin over the quadrant from the half nearest to its zero or its peak: z <= 1/2
    const bool rising = (quadrant & 1u) == 0;  // 0, 2: sin(pi/2 y); 1, 3: cos(pi/2 y)
    const bool low = y < (std::uint64_t{1} << 63);
    std::int64_t s = 0;
    if (rising == low)  // sin(pi/2 z) with z = y (rising, low) or 1 - y (falling, high)
      s = sin_quarter(low ? y : 0u - y);
    else  // cos(pi/2 z) with z = y (falling, low) or 1 - y (rising, high)
      s = cos_quarter(low ? y : 0u - y);
    return quadrant >= 2 ? -s : s;
  }
  /// The triangle's shape at phase p: -1 at 0, +1 at one half, as Q2.62.
  [[nodiscard]] static constexpr std::int64_t triangle_q62(std::uint64_t p) noexcept {
    // 4u in Q2.62 is p itself: 4u - 1 below one half, 3 - 4u above
    return p < (std::uint64_t{1} << 63) ? static_cast<std::int64_t>(p - (std::uint64_t{1} << 62))
                                        : static_cast<std::int64_t>((std::uint64_t{3} << 62) - p);
  }

 private:
  // sin(pi/2 z) and cos(pi/2 z) for z in [0, 1/2] (Q0.64), as Q2.62: Taylor coefficients
  // (-1)^n (pi/2)^(2n+1) / (2n+1)! and (-1)^n (pi/2)^(2n) / (2n)!, in Q2.62
  static constexpr std::array<std::int64_t, 7> kSin{
      7244019458077122842, -2978983596875621757, 367517370231208053, -21590780087563799,
      739904368663792,     -16596735030340,      262505142787};
  static constexpr std::array<std::int64_t, 8> kCos{
      4611686018427387904, -5689439577989151081, 1169844122888618931, -96215822532083616,
      4239339756772701,    -116223906447658,     2172507535204,       -29453008147};
  [[nodiscard]] static constexpr std::int64_t poly(const std::int64_t* c, std::size_t n,
                                                   std::uint64_t z2) noexcept {
    std::int64_t acc = c[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) acc = detail::mul_frac64(acc, z2) + c[i];
    return acc;
  }
  [[nodiscard]] static constexpr std::int64_t sin_quarter(std::uint64_t z) noexcept {
    const std::uint64_t z2 = detail::mul_u64(z, z).hi;  // Q0.64
    return detail::mul_frac64(poly(kSin.data(), kSin.size(), z2), z);
  }
  [[nodiscard]] static constexpr std::int64_t cos_quarter(std::uint64_t z) noexcept {
    const std::uint64_t z2 = detail::mul_u64(z, z).hi;
    return poly(kCos.data(), kCos.size(), z2);
  }

  Status finish(Shape sh, double amplitude, double offset, double turns_per_sample, double turns0,
                Position origin, const SamplingParams& s) noexcept {
    const ErrorInfo e = s.check();
    if (is_error(e.status)) return report(e);
    constexpr double lim = 2147483647.0;
    const double a = amplitude * s.counts_per_unit, o = offset * s.counts_per_unit;
    if (!(std::fabs(a) < lim) || !(std::fabs(o) < lim) || !(std::fabs(a) + std::fabs(o) < lim))
      return report(Status::out_of_range, "PeriodicGenerator::plan");
    if (!(turns_per_sample < 0.5))  // Nyquist
      return report(Status::out_of_range, "PeriodicGenerator::plan");
    shape_ = sh;
    amplitude_ = Displacement::from_double(a).raw();
    center_ = origin + Displacement::from_double(o);
    dphase_ = detail::to_q64(turns_per_sample);
    phase0_ = detail::to_q64(turns0);
    restart();
    return Status::ok;
  }

  Position center_{};
  std::int64_t amplitude_{0};  // counts, Q32.32
  std::uint64_t phase0_{0}, phase_{0}, dphase_{0};
  std::int64_t k_{0};
  Shape shape_{Shape::sine};
};

}  // namespace ptp
