// SPDX-License-Identifier: MIT
// ptp/core/dot.hpp — the FIRs' dot product sum w[i] x[i], written once for every scalar and unrolled,
// with the kernels a core selects for itself: two Q15 taps per instruction on the ARMv7E-M and
// ARMv8-M DSP extension (PTP_DUAL_MAC), the narrow Q15.16 sum without a long multiply on ARMv6-M
// (looped under -Os), and float in register blocks on a single-precision FPU (PTP_BLOCK_MOVES).
// Under -Os (__OPTIMIZE_SIZE__) the wide fixed-point sum is a loop too: the same sum, in less flash.
// Every kernel gives the same sum as the plain one (tests/test_scalar.cpp; on the targets,
// probes/block_verify.cpp). Interrupt: constant time, no division.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "../detail/block_moves.hpp"
#include "fixed.hpp"
#include "scalar.hpp"

// Two Q15 taps per instruction (see dot below) where the core has the DSP dual multiply and
// word loads from halfword addresses: GCC allows those on ARMv7-M by default, Clang 14 only with
// -munaligned-access (its bare-metal default is strict alignment). PTP_NO_DUAL_MAC turns it off.
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32 && defined(__ARM_FEATURE_UNALIGNED) && \
    !defined(PTP_NO_DUAL_MAC)
#include <arm_acle.h>  // __smuad, __smlad: the ARMv7E-M / ARMv8-M DSP dual multiply-accumulate
#define PTP_DUAL_MAC 1
#endif

namespace ptp {

namespace detail {
template <class A, class T, std::size_t... I>
constexpr T dot_in(const T* w, const T* x, std::index_sequence<I...>) noexcept {
  A acc;
  (acc.mac(w[I], x[I]), ...);  // straight-line: constant offsets, no loop, no index arithmetic
  return acc.value();
}
/// The same sum in a loop (-Os: N copies of a multiply-accumulate are what a size build avoids).
template <class A, std::size_t N, class T>
constexpr T dot_looped(const T* w, const T* x) noexcept {
  A acc;
  for (std::size_t i = 0; i < N; ++i) acc.mac(w[i], x[i]);
  return acc.value();
}
#if defined(PTP_DUAL_MAC)
// Two int16 taps per SMLAD: w[2i] x[2i] + w[2i+1] x[2i+1] into the int32 register. Only on the
// narrow path, where fits() has proved that no partial sum overflows int32; every partial sum of
// pairs is one of those, so SMLAD never wraps and the sum is the narrow register's exactly. A pair
// is one word load (memcpy: halfword alignment suffices, unaligned LDR is allowed on these cores).
template <class T>
inline std::int32_t pair_of(const T* p) noexcept {
  std::int32_t v{};
  __builtin_memcpy(&v, p, sizeof v);  // inlined even under -ffreestanding (std::memcpy is a call)
  return v;
}
template <class A, std::size_t N, class T, std::size_t... I>
inline T dot_pairs(const T* w, const T* x, std::index_sequence<I...>) noexcept {
  static_assert(sizeof(T) == 2, "ptp::dot: pairs of int16 raw values");
  A acc;
  acc.raw = __smuad(pair_of(w), pair_of(x));
  ((acc.raw = __smlad(pair_of(w + 2 * (I + 1)), pair_of(x + 2 * (I + 1)), acc.raw)), ...);
  if constexpr (N % 2 != 0) acc.mac(w[N - 1], x[N - 1]);
  return acc.value();
}
#endif
// The narrow register's sum for int32 raw values without a long multiply (ARMv6-M: Cortex-M0/
// M0+, where mul_wide forms each product from four 16 x 16 ones and fixes its sign). With
// a = ah 2^16 + al (ah signed, al unsigned, as mul_wide_halves takes them),
//   sum a_i b_i = 2^32 sum ah bh + 2^16 sum (ah bl + al bh) + sum al bl,
// and the three sums are kept apart, modulo 2^64 (ah bh modulo 2^32: it is shifted by 32). That
// is exact for the total whenever the total fits int64, which fits() proves on the narrow path;
// no per-product sign fix-up and no carries between the parts until the end. Defined everywhere
// so that the host tests compare it with dot_in.
// Up to halves_group taps the order is left to the compiler; longer sums pass the three sums
// through an empty asm after every group of that many taps, or GCC 12 forms every tap's halves
// first and spills them (M0+, 64 taps: 1 KB of stack instead of 168 B).
inline constexpr std::size_t halves_group = 8;
inline void halves_barrier(std::uint32_t& hh, std::uint64_t& mid, std::uint64_t& ll) noexcept {
#if defined(__GNUC__)
  __asm__ volatile("" : "+r"(hh), "+r"(mid), "+r"(ll));
#else
  (void)hh, (void)mid, (void)ll;
#endif
}
/// The three sums and one tap's contribution to them.
struct HalvesSum {
  std::uint32_t hh{0};  // sum ah bh, modulo 2^32
  std::uint64_t mid{0}, ll{0};
  constexpr void tap(std::int32_t a, std::int32_t b) noexcept { add_tap(hh, mid, ll, a, b); }
  // always inlined: as a call GCC 12 kept it out of line in the 18-tap -O2 step (M0+: 6 more
  // instructions per step)
  [[gnu::always_inline]] static constexpr void add_tap(std::uint32_t& s_hh, std::uint64_t& s_mid,
                                                       std::uint64_t& s_ll, std::int32_t a,
                                                       std::int32_t b) noexcept {
    const std::int32_t ah = a >> 16, bh = b >> 16;  // arithmetic shift (C++20)
    const std::uint32_t al = static_cast<std::uint32_t>(a) & 0xFFFFu;
    const std::uint32_t bl = static_cast<std::uint32_t>(b) & 0xFFFFu;
    const std::int32_t m1 = ah * static_cast<std::int32_t>(bl);  // |.| < 2^31
    const std::int32_t m2 = static_cast<std::int32_t>(al) * bh;
    const std::uint32_t l = al * bl;
    s_hh += static_cast<std::uint32_t>(ah * bh);  // |.| <= 2^30
    s_mid += static_cast<std::uint64_t>(std::int64_t{m1});
    s_mid += static_cast<std::uint64_t>(std::int64_t{m2});
    s_ll += l;
  }
  /// The sum into A (the narrow register: its value() rounds and saturates); a test's A may
  /// return the raw sum itself.
  template <class A>
  [[nodiscard]] constexpr auto value() const noexcept {
    A acc;
    acc.raw = static_cast<std::int64_t>((std::uint64_t{hh} << 32) + (mid << 16) + ll);  // modulo 2^64
    return acc.value();
  }
};
/// Unrolled: straight-line code for every tap (-O2).
template <class A, class T, std::size_t... I>
constexpr auto dot_halves(const T* w, const T* x, std::index_sequence<I...>) noexcept {
  static_assert(sizeof(typename T::storage_type) == 4, "ptp::dot: int32 raw values");
  // the three sums as locals: a HalvesSum object here cost GCC 12 22 more instructions per
  // 18-tap step on the M0+ (its fields kept in memory across the barriers)
  std::uint32_t hh = 0;
  std::uint64_t mid = 0, ll = 0;
  const auto tap = [&](std::int32_t a, std::int32_t b) { HalvesSum::add_tap(hh, mid, ll, a, b); };
  if constexpr (sizeof...(I) <= halves_group)
    (tap(w[I].raw(), x[I].raw()), ...);
  else
    ((tap(w[I].raw(), x[I].raw()),
      ((I + 1) % halves_group == 0 && !std::is_constant_evaluated()) ? halves_barrier(hh, mid, ll) : void()),
     ...);
  return HalvesSum{hh, mid, ll}.template value<A>();
}
/// The same sums in a loop of two taps per pass: what dot() takes under -Os (the size-lean
/// build, docs/firmware.md), where the unrolled taps would be N calls or N copies.
template <class A, std::size_t N, class T>
constexpr auto dot_halves_looped(const T* w, const T* x) noexcept {
  static_assert(sizeof(typename T::storage_type) == 4, "ptp::dot: int32 raw values");
  HalvesSum s;
  for (std::size_t i = 0; i + 1 < N; i += 2) {  // two taps per pass: half the loop's overhead
    s.tap(w[i].raw(), x[i].raw());
    s.tap(w[i + 1].raw(), x[i + 1].raw());
  }
  if constexpr (N % 2 != 0) s.tap(w[N - 1].raw(), x[N - 1].raw());
  return s.template value<A>();
}
template <class T, std::size_t... I>
constexpr T dot_fp(const T* w, const T* x, std::index_sequence<I...>) noexcept {
  T acc = w[0] * x[0];  // from the first product: no add of a zero
  ((acc += w[I + 1] * x[I + 1]), ...);
  return acc;
}
}  // namespace detail
/// sum_{i < N} w[i] x[i] in tap order, unrolled. Floating point: products and sums in T, in
/// order (the same result as the plain loop). Fixed point: exact products, one rounding and
/// saturation at the end; `narrow` (from narrow_fits when the coefficients were set) selects
/// the narrow register, which gives the same result faster.
template <std::size_t N, Scalar T>
[[nodiscard]] constexpr T dot(const T* w, const T* x, bool narrow = false) noexcept {
  static_assert(N >= 1, "ptp::dot: at least one tap");
  if constexpr (scalar_traits<T>::is_fixed) {
    using Narrow = typename scalar_traits<T>::narrow_accumulator;
    if (narrow) {
#if defined(PTP_DUAL_MAC)
      if constexpr (sizeof(typename T::storage_type) == 2 && N >= 2)
        if (!std::is_constant_evaluated())
          return detail::dot_pairs<Narrow, N>(w, x, std::make_index_sequence<N / 2 - 1>{});
#endif
#if defined(__ARM_ARCH_6M__)
      if constexpr (sizeof(typename T::storage_type) == 4) {
#if defined(__OPTIMIZE_SIZE__)
        return detail::dot_halves_looped<Narrow, N>(w, x);
#else
        return detail::dot_halves<Narrow>(w, x, std::make_index_sequence<N>{});
#endif
      }
#endif
      return detail::dot_in<Narrow>(w, x, std::make_index_sequence<N>{});
    }
#if defined(__OPTIMIZE_SIZE__)
    return detail::dot_looped<Accumulator<T>, N>(w, x);
#else
    return detail::dot_in<Accumulator<T> >(w, x, std::make_index_sequence<N>{});
#endif
  } else {
    (void)narrow;
#if defined(PTP_BLOCK_MOVES)
    if constexpr (std::is_same_v<T, float>)
      if (!std::is_constant_evaluated()) return detail::dot_blocks<N>(w, x);  // the same sums
#endif
    return detail::dot_fp(w, x, std::make_index_sequence<N - 1>{});
  }
}

}  // namespace ptp
