// SPDX-License-Identifier: MIT
// ptp/wide_int.hpp — 64 x 64-bit products for the on-target reference generators (internal).
//
// The generators (path_generator.hpp, periodic_generator.hpp) evaluate polynomials in 64-bit
// fixed point: a 1 m move at 1 nm counts needs about 40 bits beyond the count, more than float or
// a 32-bit fraction holds. C++ has no 128-bit integer on 32-bit ARM, so the products are built
// from four 32 x 32-bit ones (UMULL where the core has it; ARMv6-M, which has only a 32-bit
// MULS, from 16-bit halves). Integer arithmetic only: no floating point, no library call beyond
// what the compiler inlines. Every function is exact up to the one documented rounding.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstdint>

#include "../core/fixed.hpp"

namespace ptp::detail {

/// a b for unsigned 32-bit a, b, exactly.
[[nodiscard]] constexpr std::uint64_t mul_u32(std::uint32_t a, std::uint32_t b) noexcept {
#if defined(__ARM_ARCH_6M__)
  return mul_u32_halves(a, b);
#else
  return static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(b);  // one UMULL
#endif
}

/// The 128-bit product of two unsigned 64-bit values, as two halves.
struct U128 {
  std::uint64_t hi{0}, lo{0};
};
[[nodiscard]] constexpr U128 mul_u64(std::uint64_t a, std::uint64_t b) noexcept {
  const auto a0 = static_cast<std::uint32_t>(a), a1 = static_cast<std::uint32_t>(a >> 32);
  const auto b0 = static_cast<std::uint32_t>(b), b1 = static_cast<std::uint32_t>(b >> 32);
  const std::uint64_t p00 = mul_u32(a0, b0), p01 = mul_u32(a0, b1), p10 = mul_u32(a1, b0),
                      p11 = mul_u32(a1, b1);
  // (p01 + p10) 2^32 + p00 without overflow: the middle column in three 32-bit parts
  const std::uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);  // < 3 2^32
  U128 r;
  r.lo = (mid << 32) | (p00 & 0xFFFFFFFFu);
  r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  return r;
}

/// round(a u / 2^64) for signed a and an unsigned fraction u in [0, 1) (Q0.64): |result| <= |a|.
/// Rounds half away from zero.
[[nodiscard]] constexpr std::int64_t mul_frac64(std::int64_t a, std::uint64_t u) noexcept {
  const bool neg = a < 0;
  const std::uint64_t m = neg ? 0u - static_cast<std::uint64_t>(a) : static_cast<std::uint64_t>(a);
  const U128 p = mul_u64(m, u);
  const std::uint64_t r = p.hi + (p.lo >> 63);  // < 2^63: |a| u < |a| <= 2^63
  return neg ? -static_cast<std::int64_t>(r) : static_cast<std::int64_t>(r);
}

/// round(a b / 2^62) for signed a and b with |b| <= 2^62 (b a Q2.62 value in [-1, 1]):
/// |result| <= |a|. Rounds half away from zero.
[[nodiscard]] constexpr std::int64_t mul_q62(std::int64_t a, std::int64_t b) noexcept {
  const bool neg = (a < 0) != (b < 0);
  const std::uint64_t ma = a < 0 ? 0u - static_cast<std::uint64_t>(a) : static_cast<std::uint64_t>(a);
  const std::uint64_t mb = b < 0 ? 0u - static_cast<std::uint64_t>(b) : static_cast<std::uint64_t>(b);
  const U128 p = mul_u64(ma, mb);
  // (hi 2^64 + lo) / 2^62 = hi 4 + lo / 2^62, rounded: bit 61 of lo
  const std::uint64_t r = (p.hi << 2) + (p.lo >> 62) + ((p.lo >> 61) & 1u);
  return neg ? -static_cast<std::int64_t>(r) : static_cast<std::int64_t>(r);
}

/// a shifted by s bits: left for s > 0 (the caller guarantees no overflow), right with rounding
/// half up for s < 0.
[[nodiscard]] constexpr std::int64_t shift_round(std::int64_t a, int s) noexcept {
  if (s >= 0) return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) << s);
  const int r = -s;
  return (a >> r) + ((a >> (r - 1)) & 1);
}

}  // namespace ptp::detail
