// SPDX-License-Identifier: MIT
// ptp/core/scalar.hpp — one algorithm, written once, for float, double and ptp::fixed.
//
// Blocks never touch a scalar's representation; they go through ptp::scalar_traits<T> and the
// free helpers below (from_double, to_double, abs, clamp, is_finite, Accumulator<T>, ...).
// Floating-point and fixed-point differ only here:
//   - saturation: fixed saturates in every operation; float/double clamp where a block asks;
//   - accumulation: Accumulator<T> is T for float/double and a wide exact register for fixed;
//   - finiteness: fixed values are always finite, floats are checked.
// The dot products of the FIRs, with their per-core kernels, are in dot.hpp.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <bit>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include "fixed.hpp"

namespace ptp {

template <class T>
struct scalar_traits;  // specialised below; an unsupported T fails the Scalar concept

/// An index and the fraction beyond it (scalar_traits::split_nonneg).
template <class T>
struct index_split {
  std::int32_t index;
  T frac;
};

template <class T>
requires std::is_floating_point_v<T>
struct scalar_traits<T> {
  static constexpr bool is_fixed = false;
  struct accumulator {
    T sum{0};
    /// Start from a product (no add of a zero).
    [[nodiscard]] static constexpr accumulator of(T a, T b) noexcept { return {a * b}; }
    constexpr void mac(T a, T b) noexcept { sum += a * b; }
    constexpr void add(T a) noexcept { sum += a; }
    [[nodiscard]] constexpr T value() const noexcept { return sum; }
  };
  /// Values beyond the type's finite range saturate to it; NaN stays NaN (blocks reject it).
  [[nodiscard]] static constexpr T from_double(double v) noexcept {
    if (v > static_cast<double>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
    if (v < static_cast<double>(std::numeric_limits<T>::lowest())) return std::numeric_limits<T>::lowest();
    return static_cast<T>(v);
  }
  [[nodiscard]] static constexpr double to_double(T v) noexcept { return static_cast<double>(v); }
  [[nodiscard]] static constexpr T max() noexcept { return std::numeric_limits<T>::max(); }
  [[nodiscard]] static constexpr T lowest() noexcept { return std::numeric_limits<T>::lowest(); }
  [[nodiscard]] static constexpr bool is_finite(T v) noexcept {
    return v == v && v <= std::numeric_limits<T>::max() && v >= std::numeric_limits<T>::lowest();
  }
  /// floor(v) and v - floor(v) for 0 <= v < 2^31 (the caller has bounded it).
  [[nodiscard]] static constexpr index_split<T> split_nonneg(T v) noexcept {
    const auto i = static_cast<std::int32_t>(v);
    return {i, v - static_cast<T>(i)};
  }
  /// d * frac for |frac| < 1.
  [[nodiscard]] static constexpr T mul_fraction(T d, T frac) noexcept { return d * frac; }
  [[nodiscard]] static constexpr T from_int(std::int32_t i) noexcept { return static_cast<T>(i); }
};

template <class S, int F>
struct scalar_traits<fixed<S, F>> {
  using T = fixed<S, F>;
  static constexpr bool is_fixed = true;
  using accumulator = fixed_accumulator<S, F>;
  using narrow_accumulator = fixed_narrow_accumulator<S, F>;
  [[nodiscard]] static constexpr T from_double(double v) noexcept { return T(v); }
  [[nodiscard]] static constexpr double to_double(T v) noexcept { return v.to_double(); }
  [[nodiscard]] static constexpr T max() noexcept { return T::max(); }
  [[nodiscard]] static constexpr T lowest() noexcept { return T::min(); }
  [[nodiscard]] static constexpr bool is_finite(T) noexcept { return true; }
  /// floor(v) and v - floor(v) for v >= 0: the integer bits and the fraction bits.
  [[nodiscard]] static constexpr index_split<T> split_nonneg(T v) noexcept {
    constexpr S mask = static_cast<S>((std::int64_t{1} << F) - 1);
    return {static_cast<std::int32_t>(v.raw() >> F), T::from_raw(static_cast<S>(v.raw() & mask))};
  }
  /// d * frac for |frac| < 1, bit for bit d * frac. For int32 storage with F <= 16 |frac.raw|
  /// fits 16 bits: two 32-bit multiplies on d's halves instead of a 64-bit product (on the M0+
  /// four), and no saturation (|d frac| < |d|). Elsewhere the plain product.
  [[nodiscard]] static constexpr T mul_fraction(T d, T frac) noexcept {
    if constexpr (std::is_same_v<S, std::int32_t> && F >= 1 && F <= 16) {
      const bool neg = frac.raw() < 0;
      const std::uint32_t t =
          neg ? 0u - static_cast<std::uint32_t>(frac.raw()) : static_cast<std::uint32_t>(frac.raw());
      const std::int32_t hi = d.raw() >> 16;  // arithmetic: d = hi 2^16 + lo
      const std::uint32_t lo = static_cast<std::uint32_t>(d.raw()) & 0xFFFFu;
      // the product rounds to nearest, ties up: floor((d frac + 2^(F-1)) / 2^F). With frac = -t
      // that is -floor((d t + 2^(F-1) - 1) / 2^F); hi t 2^16 is a multiple of 2^F, so
      // floor((d t + c) / 2^F) = hi t 2^(16-F) + floor((lo t + c) / 2^F), and lo t + c < 2^32
      const std::uint32_t c = (std::uint32_t{1} << (F - 1)) - (neg ? 1u : 0u);
      const auto high = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(hi * static_cast<std::int32_t>(t)) << (16 - F));
      const auto low = static_cast<std::int32_t>((lo * t + c) >> F);
      const std::int32_t r = high + low;
      return T::from_raw(neg ? -r : r);
    } else {
      return d * frac;
    }
  }
  /// i as a fixed value, saturating; integer arithmetic only (no floating point on FPU-less cores).
  [[nodiscard]] static constexpr T from_int(std::int32_t i) noexcept {
    return T::saturate_raw(static_cast<typename T::wide_type>(i) * T::scale);
  }
};

/// What every ptp block needs from its scalar type.
template <class T>
concept Scalar = std::is_default_constructible_v<T> && std::is_trivially_copyable_v<T> &&
    requires(T a, T b, double d, typename scalar_traits<T>::accumulator acc) {
  { scalar_traits<T>::from_double(d) } -> std::same_as<T>;
  { scalar_traits<T>::to_double(a) } -> std::same_as<double>;
  { scalar_traits<T>::is_finite(a) } -> std::same_as<bool>;
  { a + b } -> std::same_as<T>;
  { a - b } -> std::same_as<T>;
  { a* b } -> std::same_as<T>;
  { a / b } -> std::same_as<T>;
  { -a } -> std::same_as<T>;
  { a < b } -> std::convertible_to<bool>;
  acc.mac(a, b);
  { acc.value() } -> std::same_as<T>;
};

template <Scalar T>
using Accumulator = typename scalar_traits<T>::accumulator;

/// true when a dot product with coefficients whose |raw| values sum to at most l1 may use the
/// narrow register (fixed point, see fixed_narrow_accumulator); false for floating point.
template <Scalar T>
[[nodiscard]] constexpr bool narrow_fits(std::uint64_t l1) noexcept {
  if constexpr (scalar_traits<T>::is_fixed) {
    return scalar_traits<T>::narrow_accumulator::fits(l1);
  } else {
    (void)l1;
    return false;
  }
}
/// sum |w_i.raw| of fixed-point coefficients (the bound narrow_fits takes).
template <Scalar T, std::size_t N>
[[nodiscard]] constexpr std::uint64_t raw_l1(const std::array<T, N>& w) noexcept {
  std::uint64_t l1 = 0;
  if constexpr (scalar_traits<T>::is_fixed)
    for (const T& c : w)
      l1 += static_cast<std::uint64_t>(c.raw() < 0 ? -std::int64_t{c.raw()} : std::int64_t{c.raw()});
  return l1;
}

// --- helpers -----------------------------------------------------------------------------------
namespace detail {
/// A block in double on an Arm core without a double-precision FPU (M0+, M3, M4F, M33) runs every
/// operation of its step as a soft-float call. Every block's set_params converts through
/// from_double<T>, so this stops such a build, unless PTP_ALLOW_SOFT_DOUBLE is defined. An error,
/// not a warning: an installed package's headers are system headers, where GCC and Clang drop
/// warnings.
template <class T>
inline constexpr bool soft_double_block = false;
#if defined(__arm__) && !(defined(__ARM_FP) && (__ARM_FP & 8)) && !defined(PTP_ALLOW_SOFT_DOUBLE)
template <>
inline constexpr bool soft_double_block<double> = true;
#endif
}  // namespace detail

template <Scalar T>
[[nodiscard]] constexpr T from_double(double v) noexcept {
  static_assert(!detail::soft_double_block<T>,
                "ptp: a block in double on a core without a double-precision FPU: its step would be "
                "soft-float calls. Use float or a fixed type, or define PTP_ALLOW_SOFT_DOUBLE");
  return scalar_traits<T>::from_double(v);
}
template <Scalar T>
[[nodiscard]] constexpr double to_double(T v) noexcept {
  return scalar_traits<T>::to_double(v);
}
template <Scalar T>
[[nodiscard]] constexpr T zero() noexcept {
  return T{};
}
/// 1, or the largest value below it for pure-fraction formats (Q15, Q31).
template <Scalar T>
[[nodiscard]] constexpr T one() noexcept {
  return from_double<T>(1.0);
}
template <Scalar T>
[[nodiscard]] constexpr bool is_finite(T v) noexcept {
  return scalar_traits<T>::is_finite(v);
}
template <Scalar T>
[[nodiscard]] constexpr T abs(T v) noexcept {
  if constexpr (std::is_same_v<T, float>)
    return __builtin_fabsf(v);  // one vabs; a compare-and-negate costs five on M4F
  else if constexpr (std::is_same_v<T, double>)
    return __builtin_fabs(v);
  else
    return v < T{} ? -v : v;  // fixed: -min() saturates to max()
}
template <Scalar T>
[[nodiscard]] constexpr T min(T a, T b) noexcept {
  return b < a ? b : a;
}
template <Scalar T>
[[nodiscard]] constexpr T max(T a, T b) noexcept {
  return a < b ? b : a;
}
/// Clamp into [lo, hi] (expects lo <= hi). NaN maps to lo so it cannot pass a limit.
template <Scalar T>
[[nodiscard]] constexpr T clamp(T v, T lo, T hi) noexcept {
  if (!(v >= lo)) return lo;
  if (v > hi) return hi;
  return v;
}
/// Saturate symmetrically to [-limit, limit] (limit >= 0); NaN maps to -limit. Floating point
/// tests |v| <= limit first: one compare on the common, in-range path.
template <Scalar T>
[[nodiscard]] constexpr T saturate(T v, T limit) noexcept {
  if constexpr (!scalar_traits<T>::is_fixed) {
    if (abs(v) <= limit) [[likely]]
      return v;
  }
  return clamp(v, -limit, limit);
}
/// The largest magnitude a block accepts as an input signal: 2^40 (about 1.1e12) for float (so
/// sums of products with coefficients up to 1e6 stay finite: no Inf, so no Inf - Inf = NaN),
/// 1e100 for double, the whole range for fixed point (which saturates anyway). Blocks clamp their
/// inputs to it. float's is a power of two so that the test |v| <= limit is one integer compare
/// against an immediate (see detail::float_abs_within_pow2).
template <Scalar T>
[[nodiscard]] constexpr T safe_limit() noexcept {
  if constexpr (scalar_traits<T>::is_fixed)
    return scalar_traits<T>::max();
  else if constexpr (sizeof(T) <= 4)
    return static_cast<T>(1099511627776.0);  // 2^40
  else
    return static_cast<T>(1e100);
}
namespace detail {
/// |v| <= 2^E (Below = false) or |v| < 2^E (Below = true) for an IEEE float, false for NaN: the
/// bits shifted left by one drop the sign, and the pattern of 2^E shifted so is an 8-bit
/// immediate. On M4F this is vmov, lsls, cmp, branch, where vabs + vcmp needs the limit loaded
/// into a register and vmrs to move the flags; on a soft-float core it replaces a library call.
/// Ordered like the magnitudes, since IEEE bit patterns of non-negative floats sort as integers.
template <int E, bool Below>
[[nodiscard]] constexpr bool float_abs_within_pow2(float v) noexcept {
  static_assert(E > -126 && E < 128, "ptp: -126 < E < 128 (a normal float power of two)");
  constexpr std::uint32_t limit2 = static_cast<std::uint32_t>(E + 127) << 24;  // (2^E bits) << 1
  const std::uint32_t mag2 = std::bit_cast<std::uint32_t>(v) << 1;
  return Below ? mag2 < limit2 : mag2 <= limit2;
}
}  // namespace detail
/// Clamp a signal into +-safe_limit<T>(). NaN maps to 0: a measurement that is not a number
/// counts as absent, so a PI holds its integral and a D term drops out, where -limit would
/// command full scale. The common
/// case costs one compare and a branch: |v| <= limit (NaN fails it) for floating point; for
/// fixed point only min() lies below -limit = -max(). The rare path stays inline: as a call it
/// made the caller save registers on every step.
template <Scalar T>
[[nodiscard]] constexpr T safe_input(T v) noexcept {
  if constexpr (scalar_traits<T>::is_fixed) {
    return v < -safe_limit<T>() ? -safe_limit<T>() : v;
  } else {
    if constexpr (std::is_same_v<T, float>) {
      if (detail::float_abs_within_pow2<40, false>(v)) [[likely]]  // |v| <= 2^40, NaN fails
        return v;
    } else {
      T mag{};
      if constexpr (std::is_same_v<T, double>)
        mag = __builtin_fabs(v);
      else
        mag = __builtin_fabsl(v);
      if (mag <= safe_limit<T>()) [[likely]]
        return v;
    }
    // beyond the limit; NaN fails both compares (the rare path only: no cost in the common one)
    return v > T{0} ? safe_limit<T>() : (v < T{0} ? -safe_limit<T>() : T{});
  }
}
/// |v| < 1, false for NaN. For float one integer compare of the bit pattern (see
/// detail::float_abs_within_pow2), otherwise |v| against one<T>().
template <Scalar T>
[[nodiscard]] constexpr bool abs_below_one(T v) noexcept {
  if constexpr (std::is_same_v<T, float>)
    return detail::float_abs_within_pow2<0, true>(v);
  else
    return abs(v) < one<T>();
}
/// The largest coefficient (gain) magnitude a parameter struct accepts (see safe_limit).
inline constexpr double max_coefficient = 1e6;
/// The largest signal magnitude (a limit, a threshold) a parameter struct accepts: at most
/// float's safe_limit (2^40), so one parameter set is valid for every scalar type that can
/// represent it.
inline constexpr double max_signal = 1e12;

/// a b >= 0, without the product's rounding in fixed point (a tiny product must not read as 0).
template <Scalar T>
[[nodiscard]] constexpr bool same_sign_or_zero(T a, T b) noexcept {
  if constexpr (scalar_traits<T>::is_fixed)
    return (a.raw() ^ b.raw()) >= 0 || a.raw() == 0 || b.raw() == 0;
  else
    return a * b >= T{};  // bounded inputs: the product is finite; a zero gives +-0 >= 0
}
/// sat(x) of eq. 18: sign(x) * min(|x|, 1).
template <Scalar T>
[[nodiscard]] constexpr T sat_unit(T v) noexcept {
  return clamp(v, -one<T>(), one<T>());
}

}  // namespace ptp
