// SPDX-License-Identifier: MIT
// ptp/core/fixed.hpp — saturating fixed-point numbers for FPU-less cores.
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

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <algorithm>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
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

#if defined(PTP_FIXED_COUNT_SATURATION)
inline std::uint32_t fixed_saturations = 0;  // see ptp::fixed_saturation_count()
#endif
// Every saturation (and NaN conversion) passes here: a counter with PTP_FIXED_COUNT_SATURATION,
// nothing at all without it. Not counted during constant evaluation.
constexpr void saturated() noexcept {
#if defined(PTP_FIXED_COUNT_SATURATION)
  if (!std::is_constant_evaluated()) ++fixed_saturations;
#endif
}

// Saturating int64 addition without UB (no __int128 on 32-bit targets).
constexpr std::int64_t sat_add64(std::int64_t a, std::int64_t b) noexcept {
  constexpr std::int64_t hi = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t lo = std::numeric_limits<std::int64_t>::min();
  if (b > 0 && a > hi - b) {
    saturated();
    return hi;
  }
  if (b < 0 && a < lo - b) {
    saturated();
    return lo;
  }
  return a + b;
}
// a * b exactly for unsigned a and b, from four 16 x 16 products with 32-bit multiplies (MULS):
// for cores without a long multiply (ARMv6-M: Cortex-M0/M0+), where a 64-bit product is a library
// call that multiplies three 32-bit pairs. Defined everywhere so that the host tests check it.
constexpr std::uint64_t mul_u32_halves(std::uint32_t a, std::uint32_t b) noexcept {
  const std::uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
  const std::uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
  const std::uint32_t mid = lh + hl;
  const std::uint32_t mid_carry = mid < lh ? 0x10000u : 0u;
  const std::uint32_t lo = ll + (mid << 16);
  const std::uint32_t hi = hh + (mid >> 16) + mid_carry + (lo < ll ? 1u : 0u);
  return (std::uint64_t{hi} << 32) | lo;
}
// The same for signed a and b, from their magnitudes.
constexpr std::int64_t mul_wide_halves(std::int32_t a, std::int32_t b) noexcept {
  const bool neg = (a < 0) != (b < 0);
  const std::uint32_t ua = a < 0 ? 0u - static_cast<std::uint32_t>(a) : static_cast<std::uint32_t>(a);
  const std::uint32_t ub = b < 0 ? 0u - static_cast<std::uint32_t>(b) : static_cast<std::uint32_t>(b);
  const std::uint64_t m = mul_u32_halves(ua, ub);  // |a b| <= 2^62: no sign overflow
  return neg ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m);
}
// A size build (-Os) on ARMv6-M keeps the 16 x 16 products in one place: inlined, they are
// about 100 bytes at every multiply (Clang 14 inlines them at -Os).
#if defined(__ARM_ARCH_6M__) && defined(__OPTIMIZE_SIZE__)
#define PTP_DETAIL_SIZE_OUTLINE [[gnu::noinline]]
#else
#define PTP_DETAIL_SIZE_OUTLINE
#endif
PTP_DETAIL_SIZE_OUTLINE constexpr std::int64_t mul_wide(std::int32_t a, std::int32_t b) noexcept {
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
    if (w > wide_type{raw_max}) {
      detail::saturated();
      return from_raw(raw_max);
    }
    if (w < wide_type{raw_min}) {
      detail::saturated();
      return from_raw(raw_min);
    }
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
      detail::saturated();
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
    if (!(v == v)) {  // NaN
      detail::saturated();
      return Storage{0};
    }
    const double s = v * detail::pow2(F);  // exact: power-of-two scaling
    if (s > static_cast<double>(raw_max) || s < static_cast<double>(raw_min)) detail::saturated();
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
      const std::int32_t p = std::int32_t{a.raw()} * std::int32_t{b.raw()};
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
    if (v > lim || v < -lim) detail::saturated();
    if (v > lim) return std::numeric_limits<std::int64_t>::max();
    if (v < -lim) return std::numeric_limits<std::int64_t>::min();
    return v * (std::int64_t{1} << F);
  }
  static constexpr fixed<S, F> clamp_to(std::int64_t r) noexcept {
    if (r > std::int64_t{std::numeric_limits<S>::max()}) {
      detail::saturated();
      return fixed<S, F>::max();
    }
    if (r < std::int64_t{std::numeric_limits<S>::min()}) {
      detail::saturated();
      return fixed<S, F>::min();
    }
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
    constexpr wide hi = std::numeric_limits<S>::max(), lo = std::numeric_limits<S>::min();
    if constexpr (sizeof(S) == 2) {
      // One clamp expression: the form GCC turns into SSAT (with the shift) on ARMv7E-M.
      const wide c = r > hi ? hi : (r < lo ? lo : r);
      if (c != r) detail::saturated();
      return fixed<S, F>::from_raw(static_cast<S>(c));
    } else {
      if (r > hi) {
        detail::saturated();
        return fixed<S, F>::max();
      }
      if (r < lo) {
        detail::saturated();
        return fixed<S, F>::min();
      }
      return fixed<S, F>::from_raw(static_cast<S>(r));
    }
  }
};

// --- interoperation --------------------------------------------------------------------------

/// Saturations counted since the last reset: every operation above that saturated (or met a NaN),
/// with PTP_FIXED_COUNT_SATURATION defined (the same in every translation unit); always 0, and
/// no code in any operation, without it. The counter is a plain uint32_t: an interrupt that
/// saturates while the main loop increments may lose a count, never a saturation's result.
inline constexpr bool fixed_saturation_counting =
#if defined(PTP_FIXED_COUNT_SATURATION)
    true;
[[nodiscard]] inline std::uint32_t fixed_saturation_count() noexcept { return detail::fixed_saturations; }
inline void reset_fixed_saturation_count() noexcept { detail::fixed_saturations = 0; }
#else
    false;
[[nodiscard]] inline std::uint32_t fixed_saturation_count() noexcept { return 0; }
inline void reset_fixed_saturation_count() noexcept {}
#endif

/// One format to another (Q15 <-> Q31 <-> Q15.16 ...): exact when To has at least as many
/// fractional bits; otherwise rounded to nearest, ties toward +inf (as a * b), and saturated
/// to To's range either way.
template <class To, class S, int F>
requires is_fixed_v<To>
[[nodiscard]] constexpr To fixed_cast(fixed<S, F> v) noexcept {
  constexpr int F2 = To::frac_bits;
  std::int64_t r = v.raw();  // |r| <= 2^31
  if constexpr (F2 >= F) {
    // |r| * 2^(F2 - F) <= 2^31 * 2^31 = 2^62: exact in int64
    r *= std::int64_t{1} << (F2 - F);
  } else {
    r = (r + (std::int64_t{1} << (F - F2 - 1))) >> (F - F2);
  }
  constexpr auto lo = std::int64_t{To::raw_min}, hi = std::int64_t{To::raw_max};
  if (r > hi || r < lo) detail::saturated();
  return To::from_raw(static_cast<typename To::storage_type>(std::clamp(r, lo, hi)));
}

/// A zero-copy view of raw integers as fixed-point values: a q15_t / q31_t buffer of CMSIS-DSP
/// (int16_t / int32_t) read and written by a ptp block without copying or reinterpreting it.
/// Raw is Fx::storage_type or its const version (a read-only view).
template <class Fx, class Raw = typename Fx::storage_type>
requires is_fixed_v<Fx> && std::is_same_v < std::remove_const_t<Raw>,
typename Fx::storage_type > class fixed_span {
 public:
  /// Element access: reads as Fx, and (for a mutable view) assigns an Fx's raw value.
  class reference {
   public:
    constexpr explicit reference(Raw* p) noexcept : p_(p) {}
    constexpr operator Fx() const noexcept { return Fx::from_raw(*p_); }  // implicit: a proxy converts
    constexpr reference& operator=(Fx v) noexcept requires(!std::is_const_v<Raw>) {
      *p_ = v.raw();
      return *this;
    }
    // one element assigned to another copies the value, not the proxy (a self-assignment writes
    // the value it has)
    // NOLINTBEGIN(bugprone-unhandled-self-assignment,cert-oop54-cpp)
    constexpr reference& operator=(const reference& o) noexcept requires(!std::is_const_v<Raw>) {
      *p_ = *o.p_;
      return *this;
    }
    // NOLINTEND(bugprone-unhandled-self-assignment,cert-oop54-cpp)
    constexpr reference& operator=(reference&& o) noexcept requires(!std::is_const_v<Raw>) {
      *p_ = *o.p_;
      return *this;
    }
    constexpr reference(const reference&) noexcept = default;
    constexpr reference(reference&&) noexcept = default;
    constexpr ~reference() = default;

   private:
    Raw* p_;
  };

  constexpr fixed_span() noexcept = default;
  constexpr explicit fixed_span(std::span<Raw> raw) noexcept : raw_(raw) {}
  [[nodiscard]] constexpr std::size_t size() const noexcept { return raw_.size(); }
  [[nodiscard]] constexpr bool empty() const noexcept { return raw_.empty(); }
  /// Unchecked, as std::span's operator[].
  [[nodiscard]] constexpr reference operator[](std::size_t i) const noexcept { return reference(&raw_[i]); }
  [[nodiscard]] constexpr std::span<Raw> raw() const noexcept { return raw_; }

 private:
  std::span<Raw> raw_{};
};

}  // namespace ptp

/// numeric_limits as for the fixed-point libraries ptp is used next to (fpm, cnl): exact, bounded,
/// not modulo (ptp saturates), no infinity or NaN; lowest() = min() = the most negative value,
/// epsilon() = one LSB.
template <class S, int F>
struct std::numeric_limits<ptp::fixed<S, F>> {
 private:
  using T = ptp::fixed<S, F>;

 public:
  static constexpr bool is_specialized = true;
  static constexpr bool is_signed = true;
  static constexpr bool is_integer = false;
  static constexpr bool is_exact = true;
  static constexpr bool has_infinity = false;
  static constexpr bool has_quiet_NaN = false;
  static constexpr bool has_signaling_NaN = false;
  static constexpr bool has_denorm_loss = false;
  static constexpr std::float_round_style round_style = std::round_to_nearest;
  static constexpr bool is_iec559 = false;
  static constexpr bool is_bounded = true;
  static constexpr bool is_modulo = false;
  static constexpr int digits = std::numeric_limits<S>::digits;  // value bits, without the sign
  static constexpr int digits10 = std::numeric_limits<S>::digits10;
  static constexpr int max_digits10 = 0;
  static constexpr int radix = 2;
  static constexpr int min_exponent = 0;
  static constexpr int min_exponent10 = 0;
  static constexpr int max_exponent = 0;
  static constexpr int max_exponent10 = 0;
  static constexpr bool traps = false;
  static constexpr bool tinyness_before = false;
  [[nodiscard]] static constexpr T min() noexcept { return T::min(); }
  [[nodiscard]] static constexpr T lowest() noexcept { return T::min(); }
  [[nodiscard]] static constexpr T max() noexcept { return T::max(); }
  [[nodiscard]] static constexpr T epsilon() noexcept { return T::epsilon(); }
  /// Half an LSB is not representable: one LSB bounds the error of round to nearest.
  [[nodiscard]] static constexpr T round_error() noexcept { return T::epsilon(); }
  [[nodiscard]] static constexpr T infinity() noexcept { return T{}; }
  [[nodiscard]] static constexpr T quiet_NaN() noexcept { return T{}; }
  [[nodiscard]] static constexpr T signaling_NaN() noexcept { return T{}; }
  [[nodiscard]] static constexpr T denorm_min() noexcept { return T{}; }  // as for integers
};
