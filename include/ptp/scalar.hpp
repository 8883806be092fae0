// ptp/scalar.hpp — one algorithm, written once, for float, double and ptp::fixed.
//
// Blocks never touch a scalar's representation; they go through ptp::scalar_traits<T> and the
// free helpers below (from_double, to_double, abs, clamp, is_finite, Accumulator<T>, ...).
// Floating-point and fixed-point differ only here:
//   - saturation: fixed saturates in every operation; float/double clamp where a block asks;
//   - accumulation: Accumulator<T> is T for float/double and a wide exact register for fixed;
//   - finiteness: fixed values are always finite, floats are checked.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "fixed.hpp"

namespace ptp {

template <class T>
struct scalar_traits;  // specialised below; an unsupported T fails the Scalar concept

template <class T>
requires std::is_floating_point_v<T>
struct scalar_traits<T> {
  static constexpr bool is_fixed = false;
  struct accumulator {
    T sum{0};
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
  /// floor(v) for v >= 0 as an index, saturating at `limit`; NaN and v < 0 give 0.
  [[nodiscard]] static constexpr std::int32_t floor_index(T v, std::int32_t limit) noexcept {
    if (!(v >= T{0})) return 0;
    if (!(v < static_cast<T>(limit))) return limit;
    return static_cast<std::int32_t>(v);
  }
  [[nodiscard]] static constexpr T from_int(std::int32_t i) noexcept { return static_cast<T>(i); }
};

template <class S, int F>
struct scalar_traits<fixed<S, F>> {
  using T = fixed<S, F>;
  static constexpr bool is_fixed = true;
  using accumulator = fixed_accumulator<S, F>;
  [[nodiscard]] static constexpr T from_double(double v) noexcept { return T(v); }
  [[nodiscard]] static constexpr double to_double(T v) noexcept { return v.to_double(); }
  [[nodiscard]] static constexpr T max() noexcept { return T::max(); }
  [[nodiscard]] static constexpr T lowest() noexcept { return T::min(); }
  [[nodiscard]] static constexpr bool is_finite(T) noexcept { return true; }
  /// floor(v) for v >= 0 as an index (an arithmetic shift of the raw value), saturating at `limit`.
  [[nodiscard]] static constexpr std::int32_t floor_index(T v, std::int32_t limit) noexcept {
    if (v.raw() <= 0) return 0;
    const std::int32_t i = static_cast<std::int32_t>(v.raw() >> F);
    return i < limit ? i : limit;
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

// --- helpers -----------------------------------------------------------------------------------
template <Scalar T>
[[nodiscard]] constexpr T from_double(double v) noexcept {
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
/// Saturate symmetrically to [-limit, limit] (limit >= 0).
template <Scalar T>
[[nodiscard]] constexpr T saturate(T v, T limit) noexcept {
  return clamp(v, -limit, limit);
}
/// The largest magnitude a block accepts as an input signal: 1e12 for float (so sums of products
/// with coefficients up to 1e6 stay finite: no Inf, so no Inf - Inf = NaN), 1e100 for double, the
/// whole range for fixed point (which saturates anyway). Blocks clamp their inputs to it.
template <Scalar T>
[[nodiscard]] constexpr T safe_limit() noexcept {
  if constexpr (scalar_traits<T>::is_fixed)
    return scalar_traits<T>::max();
  else if constexpr (sizeof(T) <= 4)
    return static_cast<T>(1e12);
  else
    return static_cast<T>(1e100);
}
/// Clamp a signal into +-safe_limit<T>() (NaN maps to -limit: defined, and finite).
template <Scalar T>
[[nodiscard]] constexpr T safe_input(T v) noexcept {
  return clamp(v, -safe_limit<T>(), safe_limit<T>());
}
/// The largest coefficient (gain) magnitude a parameter struct accepts (see safe_limit).
inline constexpr double max_coefficient = 1e6;
/// The largest signal magnitude (a limit, a threshold) a parameter struct accepts: float's
/// safe_limit, so one parameter set is valid for every scalar type that can represent it.
inline constexpr double max_signal = 1e12;

/// sat(x) of eq. 18: sign(x) * min(|x|, 1), for x = p / delta computed as p * (1/delta).
template <Scalar T>
[[nodiscard]] constexpr T sat_unit(T v) noexcept {
  return clamp(v, -one<T>(), one<T>());
}

}  // namespace ptp
