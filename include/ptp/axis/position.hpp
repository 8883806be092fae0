// SPDX-License-Identifier: MIT
// ptp/axis/position.hpp — absolute positions in integer counts, and the one place where a position
// becomes a block's scalar.
//
//   Position      an absolute position: whole sensor counts modulo 2^32 and a 32-bit fraction
//                 of a count, in one 64-bit word (Q32.32). Where the axis is never reaches a
//                 block: only differences of positions do.
//   Displacement  a difference of two positions, exact while |difference| < 2^31 counts (a
//                 2.1 m move at 1 nm counts, 1 km at 0.5 um). Differences are formed modulo
//                 2^64, so a count that wraps past 2^31 changes nothing.
//   CountScale    Displacement -> T in the loop's position unit: exact integer arithmetic, then
//                 one rounding; a value T cannot hold saturates and says so (never silently).
//
// Every block sees e = x_r - x, the reference's increments x_r(k) - x_r(k-1) and rates, formed
// here from integers: the same numbers at the origin and 1 m away, bit for bit.
//
// Interrupt: every call here is integer (and, for float T, FPU) arithmetic with no double math,
// except from_double() and CountScale::set_params (thread level: planning, configuration).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <compare>
#include <concepts>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>

#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../detail/block_moves.hpp"

namespace ptp {

class Displacement;

/// An absolute position in sensor counts: counts() modulo 2^32 and fraction() in 2^-32 counts.
class Position {
 public:
  constexpr Position() noexcept = default;
  /// A whole count (an encoder reading, or a 64-bit extended count), taken modulo 2^32 counts.
  /// Interrupt.
  template <std::integral I>
  [[nodiscard]] static constexpr Position from_counts(I c) noexcept {
    return from_raw(static_cast<std::uint64_t>(static_cast<std::uint32_t>(c)) << 32);
  }
  [[nodiscard]] static constexpr Position from_raw(std::uint64_t r) noexcept {
    Position p;
    p.raw_ = r;
    return p;
  }
  /// counts to the nearest 2^-32, modulo 2^32 counts. Thread level (double). NaN, Inf and
  /// |counts| >= 2^62 give 0: check a reading before (SensorGuard does).
  [[nodiscard]] static constexpr Position from_double(double counts) noexcept;

  [[nodiscard]] constexpr std::uint64_t raw() const noexcept { return raw_; }
  /// The whole counts below the position, modulo 2^32 (as int32).
  [[nodiscard]] constexpr std::int32_t counts() const noexcept {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(raw_ >> 32));
  }
  /// The fraction above counts(), in 2^-32 counts.
  [[nodiscard]] constexpr std::uint32_t fraction() const noexcept { return static_cast<std::uint32_t>(raw_); }
  /// counts() + fraction() as a double, in [-2^31, 2^31). Host and logs: it wraps with the count.
  [[nodiscard]] constexpr double to_double() const noexcept {
    return static_cast<double>(counts()) + static_cast<double>(fraction()) * 0x1p-32;
  }

  friend constexpr bool operator==(Position, Position) noexcept = default;

 private:
  std::uint64_t raw_{0};
};

/// A signed difference of positions in counts with a 32-bit fraction (Q32.32 in an int64).
class Displacement {
 public:
  constexpr Displacement() noexcept = default;
  [[nodiscard]] static constexpr Displacement from_raw(std::int64_t r) noexcept {
    Displacement d;
    d.raw_ = r;
    return d;
  }
  [[nodiscard]] static constexpr Displacement from_counts(std::int32_t c) noexcept {
    return from_raw(static_cast<std::int64_t>(c) * (std::int64_t{1} << 32));
  }
  /// counts to the nearest 2^-32, saturated to +-(2^31 - 2^-32). Thread level (double); NaN: 0.
  [[nodiscard]] static constexpr Displacement from_double(double counts) noexcept {
    constexpr double lim = 2147483648.0;  // 2^31
    if (!(counts == counts)) return {};
    constexpr std::int64_t top = std::numeric_limits<std::int64_t>::max();
    if (counts >= lim) return from_raw(top);
    if (counts <= -lim) return from_raw(-top);
    const double r = counts * 0x1p32;  // exact scaling; |r| < 2^63
    const auto t = static_cast<std::int64_t>(r);
    const double rest = r - static_cast<double>(t);  // in (-1, 1)
    return from_raw(rest >= 0.5 ? t + 1 : rest <= -0.5 ? t - 1 : t);
  }
  [[nodiscard]] constexpr std::int64_t raw() const noexcept { return raw_; }
  /// Whole counts, rounded towards -inf.
  [[nodiscard]] constexpr std::int32_t counts() const noexcept {
    return static_cast<std::int32_t>(raw_ >> 32);
  }
  [[nodiscard]] constexpr double to_double() const noexcept { return static_cast<double>(raw_) * 0x1p-32; }

  friend constexpr Displacement operator+(Displacement a, Displacement b) noexcept {
    return from_raw(wrap(static_cast<std::uint64_t>(a.raw_) + static_cast<std::uint64_t>(b.raw_)));
  }
  friend constexpr Displacement operator-(Displacement a, Displacement b) noexcept {
    return from_raw(wrap(static_cast<std::uint64_t>(a.raw_) - static_cast<std::uint64_t>(b.raw_)));
  }
  friend constexpr Displacement operator-(Displacement a) noexcept {
    return from_raw(wrap(0u - static_cast<std::uint64_t>(a.raw_)));
  }
  friend constexpr bool operator==(Displacement, Displacement) noexcept = default;
  friend constexpr auto operator<=>(Displacement, Displacement) noexcept = default;

  /// Modulo 2^64 as a signed value (C++20 defines the conversion).
  [[nodiscard]] static constexpr std::int64_t wrap(std::uint64_t u) noexcept {
    return static_cast<std::int64_t>(u);
  }

 private:
  std::int64_t raw_{0};
};

/// a - b, modulo 2^32 counts: exact while the true difference is below 2^31 counts.
[[nodiscard]] constexpr Displacement operator-(Position a, Position b) noexcept {
  return Displacement::from_raw(Displacement::wrap(a.raw() - b.raw()));
}
[[nodiscard]] constexpr Position operator+(Position a, Displacement d) noexcept {
  return Position::from_raw(a.raw() + static_cast<std::uint64_t>(d.raw()));
}
[[nodiscard]] constexpr Position operator-(Position a, Displacement d) noexcept {
  return Position::from_raw(a.raw() - static_cast<std::uint64_t>(d.raw()));
}

namespace detail {
/// round(v) for v >= 0 (< 2^63), half up, in constant evaluation too (std::lround is not constexpr).
[[nodiscard]] constexpr std::uint64_t round_nonneg(double v) noexcept {
  const auto t = static_cast<std::uint64_t>(v);  // towards zero
  return v - static_cast<double>(t) >= 0.5 ? t + 1 : t;
}
}  // namespace detail

constexpr Position Position::from_double(double counts) noexcept {
  constexpr double lim = 4611686018427387904.0;  // 2^62
  if (!(counts == counts) || !(counts < lim && counts > -lim)) return {};
  auto whole = static_cast<std::int64_t>(counts);                      // towards zero
  if (static_cast<double>(whole) > counts) --whole;                    // floor
  const double frac = (counts - static_cast<double>(whole)) * 0x1p32;  // [0, 2^32], exact
  auto f = detail::round_nonneg(frac);
  if (f >= (std::uint64_t{1} << 32)) {  // rounded up to the next count
    f -= std::uint64_t{1} << 32;
    ++whole;
  }
  return from_raw((static_cast<std::uint64_t>(whole) << 32) + f);
}

namespace detail {
/// A positive scale s as m 2^-e with m in [2^30, 2^31) (31 significant bits).
/// true where a 32 x 32 -> 64-bit product takes a sequence of 16-bit products (ARMv6-M).
#if defined(__ARM_ARCH_6M__)
inline constexpr bool slow_long_multiply = true;
#else
inline constexpr bool slow_long_multiply = false;
#endif
struct ScaleFactor {
  std::int32_t m{1073741824};
  int e{30};
};
/// s as a ScaleFactor; false when e would leave [0, 62] (s >= 2^31 or s < 2^-32).
[[nodiscard]] constexpr bool scale_factor(double s, ScaleFactor& out) noexcept {
  if (!(s > 0.0) || !(s < 1e300)) return false;
  int e = 0;
  while (s < 1073741824.0 && e < 200) s *= 2.0, ++e;  // 2^30
  while (s >= 2147483648.0 && e > -200) s *= 0.5, --e;
  auto m = static_cast<std::int64_t>(round_nonneg(s));
  if (m >= 2147483648) m /= 2, --e;  // rounded up to 2^31
  if (e < 0 || e > 62) return false;
  out = {static_cast<std::int32_t>(m), e};
  return true;
}
/// (a b) >> 32 for unsigned 32-bit a, b: one UMULL where the core has it.
[[nodiscard]] constexpr std::uint32_t mul_hi_u32(std::uint32_t a, std::uint32_t b) noexcept {
#if defined(__ARM_ARCH_6M__)
  return static_cast<std::uint32_t>(mul_u32_halves(a, b) >> 32);
#else
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(b)) >> 32);
#endif
}
/// floor(r m / 2^32) for a Q32.32 raw value r (|r| < 2^63) and m < 2^31, in exact products:
/// |result| < 2^62. With s = m 2^-e, r s = result 2^(32 - e) (see CountScale).
[[nodiscard]] constexpr std::int64_t scale_product(std::int64_t r, ScaleFactor f) noexcept {
  const auto hi = static_cast<std::int32_t>(r >> 32);
  const auto lo = static_cast<std::uint32_t>(static_cast<std::uint64_t>(r));
  return mul_wide(hi, f.m) + static_cast<std::int64_t>(mul_hi_u32(lo, static_cast<std::uint32_t>(f.m)));
}
/// hi + lo 2^-32 as a float (a Q32.32 displacement): float(hi) + float(lo) 2^-32, each converted
/// with one rounding, then added. On an Arm single-precision FPU one VMOV moves both words and
/// VCVT takes lo as an unsigned Q0.32 directly: four instructions where GCC and Clang emit six
/// (they never merge the 2^-32 into the conversion). Bit for bit the portable expression.
/// VMOV to two single registers takes a consecutive pair, which an asm operand cannot ask for, so
/// the pair is named: s14/s15 (Pair 7) or s12/s13 (Pair 6). Two conversions in one step (the
/// push's increment and the error) take different pairs, or GCC copies one pair away to free it.
#if defined(PTP_BLOCK_MOVES)  // (a host build, clang-tidy's too, never sees the macro)
#define PTP_DETAIL_Q32_TO_FLOAT(SA, SB)                                            \
  register float a __asm__(SA);                                                    \
  register float b __asm__(SB);                                                    \
  __asm__("vmov %0, %1, %2, %3\n\tvcvt.f32.s32 %0, %0\n\tvcvt.f32.u32 %1, %1, #32" \
          : "=&t"(a), "=&t"(b)                                                     \
          : "r"(hi), "r"(lo));                                                     \
  return a + b
#endif
template <int Pair = 7>
[[nodiscard]] constexpr float q32_32_to_float(std::int32_t hi, std::uint32_t lo) noexcept {
  static_assert(Pair == 6 || Pair == 7, "ptp::detail::q32_32_to_float: the pair s12/s13 or s14/s15");
#if defined(PTP_BLOCK_MOVES)
  if (!std::is_constant_evaluated()) {
    if constexpr (Pair == 7) {
      PTP_DETAIL_Q32_TO_FLOAT("s14", "s15");
    } else {
      PTP_DETAIL_Q32_TO_FLOAT("s12", "s13");
    }
  }
#endif
  return static_cast<float>(hi) + static_cast<float>(lo) * 0x1p-32f;
}
#if defined(PTP_BLOCK_MOVES)
#undef PTP_DETAIL_Q32_TO_FLOAT
#endif
/// a 2^-e rounded half up, e in [0, 62].
[[nodiscard]] constexpr std::int64_t round_shift(std::int64_t a, int e) noexcept {
  return e == 0 ? a : (a >> e) + ((a >> (e - 1)) & 1);
}
}  // namespace detail

/// How the loop's position unit relates to the sensor count.
enum class Units : std::uint8_t {
  counts,  ///< the loop's position unit is the count: a conversion is a shift (fixed point) or two
           ///< int-to-float conversions, no multiply. units_per_count must be 1
  scaled,  ///< pos = counts * units_per_count (set_params): one more multiply per conversion
};

/// Parameters of CountScale (and of LookaheadQueue, which holds one).
struct CountScaleParams {
  double units_per_count{1.0};  ///< the loop's position unit per sensor count (paper 2: 0.00124 um)

  [[nodiscard]] constexpr bool operator==(const CountScaleParams&) const noexcept = default;

  static constexpr const char* block = "CountScale";

  static constexpr const char* summary =
      "`ptp/axis/position.hpp`: the look-ahead queue's unit: how many of the loop's pos units one count is.";
  static constexpr const char* reference_note =  // docs/blocks.md, under the table's title
      "Held by `LookaheadQueue<T, Past, Future, Units>` (its `set_params`).";
  static constexpr auto fields() noexcept {
    return std::tuple{field("units_per_count", &CountScaleParams::units_per_count, "pos/count",
                            "the loop's position unit per sensor count (Units::counts: 1)")
                          .greater_than(0)
                          .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// Displacement -> T, in the loop's position unit.
///
/// Floating point: T(whole counts) + T(fraction 2^-32), times units_per_count for Units::scaled:
/// each term rounded once to T, then the sum (float: four instructions on an FPU). Fixed point fixed<S, F>:
/// Units::counts takes the whole counts and the fraction's top F bits (rounded down, in 32-bit
/// arithmetic); Units::scaled multiplies by M 2^-e (M a 31-bit integer, units_per_count 2^F to 1
/// part in 2^30) in exact products and rounds down once. Below 2^15 counts (an increment, a
/// tracking error) the difference is taken in Q16.16 first, its fraction below 2^-16 count
/// dropped (so the result may be 1 LSB below the exact floor): one 32 x 32-bit product, or a
/// shift when units_per_count 2^F is a power of two. Beyond +-max() the result saturates to
/// +-max() and `saturated` is set: the caller reports it.
template <Scalar T, Units U = Units::counts>
class CountScale {
 public:
  using Params = CountScaleParams;
  static constexpr Units units = U;

  /// Units::counts keeps no scale at all: its default state is zero (a constinit queue sits in
  /// .bss, not in the flash image's .data).
  constexpr CountScale() noexcept {
    if constexpr (U == Units::scaled) (void)set_params(Params{});
  }
  /// Thread level. Units::counts takes units_per_count = 1 only (invalid_parameter otherwise);
  /// a fixed-point T refuses a scale it cannot apply (out_of_range: a count of 2^(31-F) units or
  /// more, or below 2^-(62-F) units).
  /// Thread level only: validation and conversions in double.
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status) && U == Units::counts && p.units_per_count != 1.0)
      e = field_error<Params>(Status::invalid_parameter, "units_per_count");
    if (is_error(e.status)) return diag_.reject(e);
    if constexpr (U == Units::counts) {
      // nothing to keep: the conversion is fixed
    } else if constexpr (scalar_traits<T>::is_fixed) {
      // units_per_count 2^F = M 2^-e with M in [2^30, 2^31)
      detail::ScaleFactor f;
      if (!detail::scale_factor(p.units_per_count * detail::pow2(T::frac_bits), f))
        return diag_.reject(field_error<Params>(Status::out_of_range, "units_per_count"));
      factor_ = f;
      // the Q16.16 path's shift e - 16 must be in [0, 32)
      // (a power of two as a shift only where a 32 x 32 -> 64-bit product is a routine: ARMv6-M)
      fast_ = f.e < 16 || f.e >= 48                                          ? Fast::none
              : detail::slow_long_multiply && f.m == (std::int32_t{1} << 30) ? Fast::shift
                                                                             : Fast::product;
      shift_ = fast_ == Fast::none ? 0 : f.e - 16;
    } else {
      per_count_ = static_cast<T>(p.units_per_count);
    }
    if constexpr (U == Units::scaled) units_per_count_ = p.units_per_count;
    diag_.accept();
    return Status::ok;
  }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] constexpr Params params() const noexcept {
    return U == Units::counts ? Params{} : Params{.units_per_count = units_per_count_};
  }

  /// d in the loop's position unit. Interrupt. Pair: the float registers of the conversion on an
  /// FPU (detail::q32_32_to_float; two conversions in one step take different pairs).
  template <int Pair = 7>
  [[nodiscard]] PTP_CLANG_INLINE constexpr T to_units(Displacement d, bool& saturated) const noexcept {
    const std::int64_t r = d.raw();
    if constexpr (!scalar_traits<T>::is_fixed) {
      // whole counts and fraction, each converted once and added (float: four instructions on
      // an FPU, q32_32_to_float)
      const auto hi = static_cast<std::int32_t>(r >> 32);
      const auto lo = static_cast<std::uint32_t>(static_cast<std::uint64_t>(r));
      T v{};
      if constexpr (std::is_same_v<T, float>)
        v = detail::q32_32_to_float<Pair>(hi, lo);
      else
        v = static_cast<T>(hi) + static_cast<T>(lo) * static_cast<T>(0x1p-32);
      if constexpr (U == Units::counts)
        return v;
      else
        return v * per_count_;
    } else {
      using S = typename T::storage_type;
      constexpr int F = T::frac_bits;
      constexpr std::int64_t top = std::numeric_limits<S>::max();
      std::int64_t v = 0;
      if constexpr (U == Units::counts) {
        // floor(d 2^F): the whole counts must fit S's integer bits, then the fraction's top F bits
        // join them, all in 32-bit arithmetic
        const auto hi = static_cast<std::int32_t>(r >> 32);
        const auto lo = static_cast<std::uint32_t>(static_cast<std::uint64_t>(r));
        constexpr std::int32_t whole = std::int32_t{1} << (std::numeric_limits<S>::digits - F);  // 2^I
        if (hi < -whole || hi >= whole) [[unlikely]] {
          saturated = true;
          return hi > 0 ? T::max() : -T::max();
        }
        std::uint32_t frac = 0;
        if constexpr (F > 0) frac = lo >> (32 - F);
        v = static_cast<std::int32_t>((static_cast<std::uint32_t>(hi) << F) | frac);
        if (v < -top) [[unlikely]] {  // min(): beyond -max(), where the blocks' inputs end
          saturated = true;
          return -T::max();
        }
        return T::from_raw(static_cast<S>(v));
      } else {
        const auto hi = static_cast<std::int32_t>(r >> 32);
        if (fast_ != Fast::none && hi >= -32768 && hi < 32768) [[likely]] {
          // the common case, |d| < 2^15 counts: d in Q16.16 (the fraction below 2^-16 count
          // dropped) times M 2^-32, one 32 x 32-bit product (a shift for M = 2^30), then
          // floor(. 2^-(e - 16)); all 32-bit, the saturation test too
          const auto d16 =
              static_cast<std::int32_t>((static_cast<std::uint32_t>(hi) << 16) |
                                        (static_cast<std::uint32_t>(static_cast<std::uint64_t>(r)) >> 16));
          std::int32_t v32 = 0;
          if (detail::slow_long_multiply && fast_ == Fast::shift)
            v32 = d16 >> (shift_ + 2);
          else
            v32 = static_cast<std::int32_t>(detail::mul_wide(d16, factor_.m) >> 32) >> shift_;
          if constexpr (sizeof(S) < 4) {
            if (v32 > static_cast<std::int32_t>(top) || v32 < -static_cast<std::int32_t>(top)) [[unlikely]] {
              saturated = true;
              return v32 > 0 ? T::max() : -T::max();
            }
          } else if (v32 == std::numeric_limits<std::int32_t>::min()) [[unlikely]] {
            saturated = true;
            return -T::max();
          }
          return T::from_raw(static_cast<S>(v32));
        } else {
          // (hi 2^32 + lo) M 2^-(32 + e): both products exact, |P| < 2^62, floor(P 2^-e)
          v = detail::scale_product(r, factor_) >> factor_.e;
        }
      }
      if (v > top || v < -top) [[unlikely]] {
        saturated = true;
        return v > 0 ? T::max() : -T::max();
      }
      return T::from_raw(static_cast<S>(v));
    }
  }

 private:
  double units_per_count_{0.0};       // Units::scaled
  T per_count_{};                     // floating point, Units::scaled
  detail::ScaleFactor factor_{0, 0};  // fixed point, Units::scaled
  enum class Fast : std::uint8_t { none, product, shift };
  Fast fast_{Fast::none};  // fixed point, Units::scaled: the Q16.16 path, and how
  int shift_{0};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
