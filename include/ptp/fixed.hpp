// ptp/fixed.hpp — saturating fixed-point numbers for FPU-less cores.
//
// fixed<Storage, F> stores value = raw / 2^F in a signed Storage integer (int16_t or int32_t).
// Integer bits (without sign): I = digits(Storage) - F. Q15 = fixed<int16_t, 15>,
// Q31 = fixed<int32_t, 31>; a control-loop format such as Q15.16 = fixed<int32_t, 16>.
//
// Every operation is constexpr, computes in a wide intermediate (int32 for int16 storage, int64
// for int32 storage), rounds as documented below and SATURATES to [min(), max()]. Nothing wraps
// and nothing is undefined behaviour, division by zero included.
//
//   operation       intermediate            rounding                        overflow
//   from_double     exact (x * 2^F)         nearest, ties away from zero    saturate; NaN -> 0
//   to_double       exact                   none                            none
//   a + b, a - b    wide sum                exact                           saturate
//   -a, abs(a)      wide                    exact                           -min() -> max()
//   a * b           wide product, 2F frac   nearest, ties toward +inf       saturate
//                                           ((p + 2^(F-1)) >> F)
//   a / b           (a * 2^F) / b, wide     nearest, ties away from zero    saturate;
//                                                                           x/0 -> max() (x>0),
//                                                                           min() (x<0), 0 (x=0)
//   mac (see fixed_accumulator): products kept exact (2F fractional bits) in an int64 sum that
//        saturates at +-2^63 (never wraps); from_acc rounds to nearest (ties toward +inf) and
//        saturates once at the end — the CMSIS-DSP "wide accumulator" scheme. For int16 storage
//        the sum is exact (and needs no per-product check) for up to 2^33 full-scale products;
//        for int32 storage with large
//        F (Q31) a partial sum above 2^(63-2F) in value saturates: scale inputs down by
//        log2(taps) when running Q31 near full scale (as CMSIS advises for arm_fir_q31).
//
// one() does not exist when F == digits (Q15, Q31): 1.0 saturates to max() = 1 - 2^-F.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <compare>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace ptp {

namespace detail {
template <class S>
struct fixed_wide;
template <>
struct fixed_wide<std::int16_t> {
  using type = std::int32_t;
};
template <>
struct fixed_wide<std::int32_t> {
  using type = std::int64_t;
};

// 2^n as a double, constexpr (std::ldexp is not constexpr in C++20).
constexpr double pow2(int n) noexcept {
  double r = 1.0;
  for (int i = 0; i < n; ++i) r *= 2.0;
  for (int i = 0; i > n; --i) r *= 0.5;
  return r;
}

// Saturating int64 addition without UB (no __int128 on 32-bit targets).
constexpr std::int64_t sat_add64(std::int64_t a, std::int64_t b) noexcept {
  constexpr std::int64_t hi = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t lo = std::numeric_limits<std::int64_t>::min();
  if (b > 0 && a > hi - b) return hi;
  if (b < 0 && a < lo - b) return lo;
  return a + b;
}
// a * b exactly, from four 16 x 16 products with 32-bit multiplies (MULS): for cores without a
// long multiply (ARMv6-M: Cortex-M0/M0+), where int64 * int64 is a library call that multiplies
// three 32-bit pairs. Defined everywhere so that the host tests check it.
constexpr std::int64_t mul_wide_halves(std::int32_t a, std::int32_t b) noexcept {
  const bool neg = (a < 0) != (b < 0);
  const std::uint32_t ua = a < 0 ? 0u - static_cast<std::uint32_t>(a) : static_cast<std::uint32_t>(a);
  const std::uint32_t ub = b < 0 ? 0u - static_cast<std::uint32_t>(b) : static_cast<std::uint32_t>(b);
  const std::uint32_t al = ua & 0xFFFFu, ah = ua >> 16, bl = ub & 0xFFFFu, bh = ub >> 16;
  const std::uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
  const std::uint32_t mid = lh + hl;
  const std::uint32_t mid_carry = mid < lh ? 0x10000u : 0u;
  const std::uint32_t lo = ll + (mid << 16);
  const std::uint32_t hi = hh + (mid >> 16) + mid_carry + (lo < ll ? 1u : 0u);
  const std::uint64_t m = (std::uint64_t{hi} << 32) | lo;  // |a b| <= 2^62: no sign overflow
  return neg ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m);
}
constexpr std::int64_t mul_wide(std::int32_t a, std::int32_t b) noexcept {
#if defined(__ARM_ARCH_6M__)
  return mul_wide_halves(a, b);
#else
  return std::int64_t{a} * std::int64_t{b};  // one SMULL where the core has it
#endif
}
}  // namespace detail

template <class Storage, int F>
class fixed {
  static_assert(std::is_same_v<Storage, std::int16_t> || std::is_same_v<Storage, std::int32_t>,
                "ptp::fixed: Storage must be std::int16_t or std::int32_t");
  static_assert(F >= 0 && F <= std::numeric_limits<Storage>::digits,
                "ptp::fixed: fractional bits F must be in [0, digits(Storage)]");

 public:
  using storage_type = Storage;
  using wide_type = typename detail::fixed_wide<Storage>::type;
  static constexpr int frac_bits = F;
  static constexpr int int_bits = std::numeric_limits<Storage>::digits - F;
  static constexpr Storage raw_max = std::numeric_limits<Storage>::max();
  static constexpr Storage raw_min = std::numeric_limits<Storage>::min();
  /// 2^F as a wide integer (always representable in wide_type).
  static constexpr wide_type scale = wide_type{1} << F;

  constexpr fixed() noexcept = default;

  /// From floating point: round to nearest (ties away from zero), saturate, NaN -> 0.
  template <class Fp>
  requires std::is_floating_point_v<Fp>
  constexpr explicit fixed(Fp v) noexcept : raw_(from_floating(static_cast<double>(v))) {}

  [[nodiscard]] static constexpr fixed from_raw(Storage r) noexcept {
    fixed f;
    f.raw_ = r;
    return f;
  }
  /// Saturate a wide integer (already at F fractional bits) into Storage.
  [[nodiscard]] static constexpr fixed saturate_raw(wide_type w) noexcept {
    if (w > wide_type{raw_max}) return from_raw(raw_max);
    if (w < wide_type{raw_min}) return from_raw(raw_min);
    return from_raw(static_cast<Storage>(w));
  }
  [[nodiscard]] static constexpr fixed from_double(double v) noexcept { return fixed(v); }

  [[nodiscard]] static constexpr fixed max() noexcept { return from_raw(raw_max); }
  [[nodiscard]] static constexpr fixed min() noexcept { return from_raw(raw_min); }
  /// The resolution: one least-significant bit, 2^-F.
  [[nodiscard]] static constexpr fixed epsilon() noexcept { return from_raw(Storage{1}); }

  [[nodiscard]] constexpr Storage raw() const noexcept { return raw_; }
  [[nodiscard]] constexpr double to_double() const noexcept {
    return static_cast<double>(raw_) / detail::pow2(F);
  }
  template <class Fp>
  requires std::is_floating_point_v<Fp>
  constexpr explicit operator Fp() const noexcept { return static_cast<Fp>(to_double()); }

  // --- arithmetic: wide intermediate, documented rounding, saturation ----------------------
  friend constexpr fixed operator+(fixed a, fixed b) noexcept {
    if constexpr (sizeof(Storage) == 4) {  // 32-bit add with an overflow test, not a 64-bit sum
      Storage r{};
      if (__builtin_add_overflow(a.raw_, b.raw_, &r)) [[unlikely]]
        return a.raw_ < 0 ? min() : max();
      return from_raw(r);
    } else {
      return saturate_raw(wide_type{a.raw_} + wide_type{b.raw_});
    }
  }
  friend constexpr fixed operator-(fixed a, fixed b) noexcept {
    if constexpr (sizeof(Storage) == 4) {
      Storage r{};
      if (__builtin_sub_overflow(a.raw_, b.raw_, &r)) [[unlikely]]
        return a.raw_ < 0 ? min() : max();
      return from_raw(r);
    } else {
      return saturate_raw(wide_type{a.raw_} - wide_type{b.raw_});
    }
  }
  friend constexpr fixed operator-(fixed a) noexcept { return saturate_raw(-wide_type{a.raw_}); }
  friend constexpr fixed operator+(fixed a) noexcept { return a; }

  friend constexpr fixed operator*(fixed a, fixed b) noexcept {
    wide_type p{};  // exact: |p| <= 2^(2*digits)
    if constexpr (sizeof(Storage) == 4)
      p = detail::mul_wide(a.raw_, b.raw_);
    else
      p = wide_type{a.raw_} * wide_type{b.raw_};
    if constexpr (F == 0) {
      return saturate_raw(p);
    } else {
      // Round to nearest, ties toward +inf; >> of a negative value is arithmetic in C++20.
      return saturate_raw((p + (wide_type{1} << (F - 1))) >> F);
    }
  }

  friend constexpr fixed operator/(fixed a, fixed b) noexcept {
    if (b.raw_ == 0) {  // documented: saturate in the direction of the dividend
      if (a.raw_ > 0) return max();
      if (a.raw_ < 0) return min();
      return fixed{};
    }
    const wide_type n = wide_type{a.raw_} * scale;  // exact: |n| <= 2^(digits+F) <= 2^(2*digits)
    const wide_type d = wide_type{b.raw_};
    wide_type q = n / d;
    const wide_type r = n % d;
    const wide_type ar = r < 0 ? -r : r;
    const wide_type ad = d < 0 ? -d : d;
    if (2 * ar >= ad) q += ((n < 0) == (d < 0)) ? 1 : -1;  // ties away from zero
    return saturate_raw(q);
  }

  constexpr fixed& operator+=(fixed o) noexcept { return *this = *this + o; }
  constexpr fixed& operator-=(fixed o) noexcept { return *this = *this - o; }
  constexpr fixed& operator*=(fixed o) noexcept { return *this = *this * o; }
  constexpr fixed& operator/=(fixed o) noexcept { return *this = *this / o; }

  friend constexpr bool operator==(fixed a, fixed b) noexcept = default;
  friend constexpr auto operator<=>(fixed a, fixed b) noexcept = default;

 private:
  static constexpr Storage from_floating(double v) noexcept {
    if (!(v == v)) return Storage{0};      // NaN
    const double s = v * detail::pow2(F);  // exact: power-of-two scaling
    if (s >= static_cast<double>(raw_max)) return raw_max;
    if (s <= static_cast<double>(raw_min)) return raw_min;
    // |s| < 2^31 here, so the truncating cast is defined; the remainder is exact.
    auto t = static_cast<std::int64_t>(s);
    const double frac = s - static_cast<double>(t);
    if (frac >= 0.5) ++t;
    if (frac <= -0.5) --t;
    if (t > raw_max) return raw_max;
    if (t < raw_min) return raw_min;
    return static_cast<Storage>(t);
  }

  Storage raw_{0};
};

using q15 = fixed<std::int16_t, 15>;  ///< [-1, 1 - 2^-15]
using q31 = fixed<std::int32_t, 31>;  ///< [-1, 1 - 2^-31]

template <class T>
struct is_fixed : std::false_type {};
template <class S, int F>
struct is_fixed<fixed<S, F>> : std::true_type {};
template <class T>
inline constexpr bool is_fixed_v = is_fixed<T>::value;

/// Wide multiply-accumulate register for fixed<S, F>: sum of exact products (2F fractional
/// bits) in int64, saturating at +-2^63. See the table at the top of this header.
template <class S, int F>
struct fixed_accumulator {
  std::int64_t raw{0};

  /// Start from a product (exact).
  [[nodiscard]] static constexpr fixed_accumulator of(fixed<S, F> a, fixed<S, F> b) noexcept {
    fixed_accumulator acc;
    acc.mac(a, b);
    return acc;
  }

  constexpr void mac(fixed<S, F> a, fixed<S, F> b) noexcept {
    if constexpr (sizeof(S) == 2) {
      // int16 x int16 fits in int32: one 32-bit multiply (MULS on M0+, no 64-bit library call)
      const std::int64_t p = std::int32_t{a.raw()} * std::int32_t{b.raw()};
      // |p| <= 2^30: the int64 sum cannot overflow before 2^33 products, far beyond any block
      // (a FIR's taps are a compile-time count), so the per-product check is skipped; value()
      // still rounds and saturates.
      raw += p;
    } else {
      raw = detail::sat_add64(raw, detail::mul_wide(a.raw(), b.raw()));
    }
  }
  /// Add a value at F fractional bits (shifted up to 2F, saturating).
  constexpr void add(fixed<S, F> a) noexcept {
    raw = detail::sat_add64(raw, shift_up(std::int64_t{a.raw()}));
  }
  /// Round to nearest (ties toward +inf) back to F fractional bits and saturate.
  [[nodiscard]] constexpr fixed<S, F> value() const noexcept {
    if constexpr (F == 0) {
      return clamp_to(raw);
    } else {
      const std::int64_t half = std::int64_t{1} << (F - 1);
      return clamp_to(detail::sat_add64(raw, half) >> F);
    }
  }

 private:
  static constexpr std::int64_t shift_up(std::int64_t v) noexcept {
    constexpr std::int64_t lim = std::numeric_limits<std::int64_t>::max() >> F;
    if (v > lim) return std::numeric_limits<std::int64_t>::max();
    if (v < -lim) return std::numeric_limits<std::int64_t>::min();
    return v * (std::int64_t{1} << F);
  }
  static constexpr fixed<S, F> clamp_to(std::int64_t r) noexcept {
    if (r > std::int64_t{std::numeric_limits<S>::max()}) return fixed<S, F>::max();
    if (r < std::int64_t{std::numeric_limits<S>::min()}) return fixed<S, F>::min();
    return fixed<S, F>::from_raw(static_cast<S>(r));
  }
};

/// The narrow multiply-accumulate register: int32 for int16 storage (Q15: one 32-bit multiply
/// and add per product, SMLABB-class code), int64 without the per-product saturation check for
/// int32 storage. It is exact and cannot overflow when fits(l1) holds, where l1 is the sum of
/// the coefficients' |raw| values (any input raw value, min() included): then every partial sum
/// is bounded by l1 * 2^(digits) + 2^(F-1) <= the register's max. value() rounds and saturates
/// exactly as fixed_accumulator's does, so both give the same result whenever fits(l1) holds.
/// A block checks fits() when its coefficients are set (Fir, FirIncrement) and falls back to the
/// wide register when it does not.
template <class S, int F>
struct fixed_narrow_accumulator {
  using wide = std::conditional_t<sizeof(S) == 2, std::int32_t, std::int64_t>;
  wide raw{0};

  /// true when the sum of n products w_i x_i with sum |w_i.raw| <= l1 cannot overflow `wide`.
  [[nodiscard]] static constexpr bool fits(std::uint64_t l1) noexcept {
    constexpr std::uint64_t in_max = std::uint64_t{1} << std::numeric_limits<S>::digits;  // |min()|
    constexpr std::uint64_t half = F > 0 ? std::uint64_t{1} << (F > 0 ? F - 1 : 0) : 0;
    constexpr auto lim = static_cast<std::uint64_t>(std::numeric_limits<wide>::max());
    return l1 <= (lim - half) / in_max;
  }
  constexpr void mac(fixed<S, F> a, fixed<S, F> b) noexcept {
    if constexpr (sizeof(S) == 2)
      raw += wide{a.raw()} * wide{b.raw()};
    else
      raw += detail::mul_wide(a.raw(), b.raw());
  }
  [[nodiscard]] constexpr fixed<S, F> value() const noexcept {
    wide r = raw;
    if constexpr (F > 0) r = (r + (wide{1} << (F - 1))) >> F;
    if (r > wide{std::numeric_limits<S>::max()}) return fixed<S, F>::max();
    if (r < wide{std::numeric_limits<S>::min()}) return fixed<S, F>::min();
    return fixed<S, F>::from_raw(static_cast<S>(r));
  }
};

}  // namespace ptp
