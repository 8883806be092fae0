// SPDX-License-Identifier: MIT
// ptp/block_moves.hpp — float loads and stores in blocks on Arm cores with a single-precision FPU.
//
// On Cortex-M4F, M7 and M33 one VLDM or VSTM moves a run of consecutive floats in one instruction
// where GCC 12 and Clang 14 emit one VLDR/VSTR per value: they never merge floating-point loads.
// Only the moves are written here: every product and sum stays C++ in the same order, so results
// are bit for bit those of the portable code (the firmware tests verify them on the target).
// The rest of ptp does not see this header's registers; on other targets it defines nothing.
// PTP_NO_BLOCK_MOVES turns it off.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

#if defined(__GNUC__) && defined(__ARM_FP) && (__ARM_FP & 4) && defined(__thumb2__) && \
    !defined(PTP_NO_BLOCK_MOVES)
#define PTP_BLOCK_MOVES 1
#endif

#if defined(PTP_BLOCK_MOVES)
namespace ptp::detail {

/// Taps per block of dot_blocks: the weights go to s0..s6, the samples to s8..s14, so s7 and s15
/// stay free for the running sum and no callee-saved register (s16..s31) has to be saved.
inline constexpr std::size_t vfp_block = 7;

// The register lists as literals (an asm template cannot be built at compile time in C++20).
// (the last block does not advance the pointers: the caller's base register then needs no copy)
#define PTP_DETAIL_VLD2(LW, LX)                                                                            \
  do {                                                                                                     \
    if constexpr (Last)                                                                                    \
      __asm__("vldmia %[w], " LW "\n\tvldmia %[x], " LX                                                    \
              : "=t"(a0), "=t"(a1), "=t"(a2), "=t"(a3), "=t"(a4), "=t"(a5), "=t"(a6), "=t"(b0), "=t"(b1),  \
                "=t"(b2), "=t"(b3), "=t"(b4), "=t"(b5), "=t"(b6)                                           \
              : [w] "r"(w), [x] "r"(x), "m"(*static_cast<const float(*)[K]>(static_cast<const void*>(w))), \
                "m"(*static_cast<const float(*)[K]>(static_cast<const void*>(x))));                        \
    else                                                                                                   \
      __asm__("vldmia %[w]!, " LW "\n\tvldmia %[x]!, " LX                                                  \
              : "=t"(a0), "=t"(a1), "=t"(a2), "=t"(a3), "=t"(a4), "=t"(a5), "=t"(a6), "=t"(b0), "=t"(b1),  \
                "=t"(b2), "=t"(b3), "=t"(b4), "=t"(b5), "=t"(b6), [w] "+r"(w), [x] "+r"(x)                 \
              : "m"(*static_cast<const float(*)[K]>(static_cast<const void*>(w))),                         \
                "m"(*static_cast<const float(*)[K]>(static_cast<const void*>(x))));                        \
  } while (false)

/// The block's products in tap order (constant indices: a and b stay registers).
template <bool First, std::size_t... I>
PTP_CLANG_INLINE inline void block_sum(const std::array<float, vfp_block>& a,
                                       const std::array<float, vfp_block>& b, float& acc,
                                       std::index_sequence<I...>) noexcept {
  if constexpr (First) {
    acc = a[0] * b[0];
    ((acc += a[I + 1] * b[I + 1]), ...);
  } else {
    ((acc += a[I] * b[I]), ...);
  }
}

/// acc (+)= sum of the products of w[0, K) and x[0, K) in tap order (the first block starts from
/// its first product, as the portable dot does); two loads, and both pointers advance by K (but
/// for the Last block). Registers a block does not load are declared written all the same (and
/// never read).
template <std::size_t K, bool First, bool Last>
PTP_CLANG_INLINE inline void dot_block(const float*& w, const float*& x, float& acc) noexcept {
  static_assert(K >= 1 && K <= vfp_block, "ptp::detail::dot_block: 1 to 7 taps");
  register float a0 __asm__("s0"), a1 __asm__("s1"), a2 __asm__("s2"), a3 __asm__("s3"), a4 __asm__("s4"),
      a5 __asm__("s5"), a6 __asm__("s6");
  register float b0 __asm__("s8"), b1 __asm__("s9"), b2 __asm__("s10"), b3 __asm__("s11"), b4 __asm__("s12"),
      b5 __asm__("s13"), b6 __asm__("s14");
  if constexpr (K == 1)
    PTP_DETAIL_VLD2("{s0}", "{s8}");
  else if constexpr (K == 2)
    PTP_DETAIL_VLD2("{s0-s1}", "{s8-s9}");
  else if constexpr (K == 3)
    PTP_DETAIL_VLD2("{s0-s2}", "{s8-s10}");
  else if constexpr (K == 4)
    PTP_DETAIL_VLD2("{s0-s3}", "{s8-s11}");
  else if constexpr (K == 5)
    PTP_DETAIL_VLD2("{s0-s4}", "{s8-s12}");
  else if constexpr (K == 6)
    PTP_DETAIL_VLD2("{s0-s5}", "{s8-s13}");
  else
    PTP_DETAIL_VLD2("{s0-s6}", "{s8-s14}");
  const std::array<float, vfp_block> a{a0, a1, a2, a3, a4, a5, a6}, b{b0, b1, b2, b3, b4, b5, b6};
  block_sum<First>(a, b, acc, std::make_index_sequence < First ? K - 1 : K > {});
}
#undef PTP_DETAIL_VLD2

template <std::size_t N, std::size_t... B>
PTP_CLANG_INLINE inline void dot_all_blocks(const float* w, const float* x, float& acc,
                                            std::index_sequence<B...>) noexcept {
  constexpr std::size_t last = (N + vfp_block - 1) / vfp_block - 1;
  (dot_block<(N - B * vfp_block < vfp_block ? N - B * vfp_block : vfp_block), B == 0, B == last>(w, x, acc),
   ...);
}
/// sum_{i < N} w[i] x[i] in tap order, loaded in blocks of 7 taps.
template <std::size_t N>
PTP_CLANG_INLINE inline float dot_blocks(const float* w, const float* x) noexcept {
  float acc = 0.0f;
  dot_all_blocks<N>(w, x, acc, std::make_index_sequence<(N + vfp_block - 1) / vfp_block>{});
  return acc;
}

// d[i] = d[i + 1] for i < N - 1, d[N - 1] = v: loads d[0, N) to s0.., stores s1..sN with v in sN.
#define PTP_DETAIL_VSHIFT(VREG, LL, LS, ...)          \
  do {                                                \
    register float vv __asm__(VREG) = v;              \
    __asm__("vldmia %[d], " LL "\n\tvstmia %[d], " LS \
            : "+m"(*d)                                \
            : [d] "r"(d->data()), "t"(vv)             \
            : __VA_ARGS__);                           \
  } while (false)

/// The push of a float delay line of 4 to 8 elements: two instructions (ShiftLine takes it from 4
/// on: below, its few moves share their loads with the reader and are as short).
template <std::size_t N>
PTP_CLANG_INLINE inline void vfp_shift_push(std::array<float, N>* d, float v) noexcept {
  static_assert(N >= 4 && N <= 8, "ptp::detail::vfp_shift_push: 4 to 8 floats");
  if constexpr (N == 4)
    PTP_DETAIL_VSHIFT("s4", "{s0-s3}", "{s1-s4}", "s0", "s1", "s2", "s3");
  else if constexpr (N == 5)
    PTP_DETAIL_VSHIFT("s5", "{s0-s4}", "{s1-s5}", "s0", "s1", "s2", "s3", "s4");
  else if constexpr (N == 6)
    PTP_DETAIL_VSHIFT("s6", "{s0-s5}", "{s1-s6}", "s0", "s1", "s2", "s3", "s4", "s5");
  else if constexpr (N == 7)
    PTP_DETAIL_VSHIFT("s7", "{s0-s6}", "{s1-s7}", "s0", "s1", "s2", "s3", "s4", "s5", "s6");
  else
    PTP_DETAIL_VSHIFT("s8", "{s0-s7}", "{s1-s8}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7");
}
#undef PTP_DETAIL_VSHIFT
/// K floats from src to dst, both advanced by K (one VLDM and one VSTM through s0..s(K-1)).
template <std::size_t K, std::size_t N>
PTP_CLANG_INLINE inline void vfp_move_chunk(std::array<float, N>* a, float*& src, float*& dst) noexcept {
  static_assert(K >= 1 && K <= 8, "ptp::detail::vfp_move_chunk: 1 to 8 floats");
  if constexpr (K == 1)
    __asm__(
        "vldmia %[s]!, "
        "{s0}"
        "\n\tvstmia %[d]!, "
        "{s0}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0");
  else if constexpr (K == 2)
    __asm__(
        "vldmia %[s]!, "
        "{s0-s1}"
        "\n\tvstmia %[d]!, "
        "{s0-s1}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0", "s1");
  else if constexpr (K == 3)
    __asm__(
        "vldmia %[s]!, "
        "{s0-s2}"
        "\n\tvstmia %[d]!, "
        "{s0-s2}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0", "s1", "s2");
  else if constexpr (K == 4)
    __asm__(
        "vldmia %[s]!, "
        "{s0-s3}"
        "\n\tvstmia %[d]!, "
        "{s0-s3}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0", "s1", "s2", "s3");
  else if constexpr (K == 5)
    __asm__(
        "vldmia %[s]!, "
        "{s0-s4}"
        "\n\tvstmia %[d]!, "
        "{s0-s4}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0", "s1", "s2", "s3", "s4");
  else if constexpr (K == 6)
    __asm__(
        "vldmia %[s]!, "
        "{s0-s5}"
        "\n\tvstmia %[d]!, "
        "{s0-s5}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0", "s1", "s2", "s3", "s4", "s5");
  else if constexpr (K == 7)
    __asm__(
        "vldmia %[s]!, "
        "{s0-s6}"
        "\n\tvstmia %[d]!, "
        "{s0-s6}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0", "s1", "s2", "s3", "s4", "s5", "s6");
  else if constexpr (K == 8)
    __asm__(
        "vldmia %[s]!, "
        "{s0-s7}"
        "\n\tvstmia %[d]!, "
        "{s0-s7}"
        : [s] "+r"(src), [d] "+r"(dst), "+m"(*a)
        :
        : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7");
}
template <std::size_t N, std::size_t... C>
PTP_CLANG_INLINE inline void vfp_move_chunks(std::array<float, N>* a, float* src, float* dst,
                                             std::index_sequence<C...>) noexcept {
  constexpr std::size_t moved = N - 1;
  (vfp_move_chunk<(moved - C * 8 < 8 ? moved - C * 8 : 8)>(a, src, dst), ...);
}
/// The push of a long float delay line (9 to 33 elements): the N - 1 older elements move down in
/// blocks of 8 (two instructions each, both pointers advancing), then v is stored. Against a
/// ring: no head arithmetic or wrap, and the readers' window is at a constant address.
template <std::size_t N>
PTP_CLANG_INLINE inline void vfp_shift_push_long(std::array<float, N>* a, float v) noexcept {
  static_assert(N >= 9 && N <= 33, "ptp::detail::vfp_shift_push_long: 9 to 33 floats");
  vfp_move_chunks(a, a->data() + 1, a->data(), std::make_index_sequence<(N - 1 + 7) / 8>{});
  (*a)[N - 1] = v;
}
// a[i] = a[i + 1] for i < N, a[N] = the 64-bit word (lo, hi): the words go through d0..dN, the
// new one in d(N + 1), all at one address (the VSHIFT pattern on 64-bit elements); with Old, the
// old a[N] leaves dN for the caller (the reference's increment needs it)
#define PTP_DETAIL_DPUSH(NEW, LL, OLD, LS, ...)                                                \
  do {                                                                                         \
    if constexpr (Old)                                                                         \
      __asm__("vmov " NEW ", %[lo], %[hi]\n\tvldmia %[p], " LL "\n\tvmov %[olo], %[ohi], " OLD \
              "\n\tvstmia %[p], " LS                                                           \
              : "+m"(*a), [olo] "=&r"(olo), [ohi] "=&r"(ohi)                                   \
              : [p] "r"(static_cast<void*>(a->data())), [lo] "r"(lo), [hi] "r"(hi)             \
              : __VA_ARGS__);                                                                  \
    else                                                                                       \
      __asm__("vmov " NEW ", %[lo], %[hi]\n\tvldmia %[p], " LL "\n\tvstmia %[p], " LS          \
              : "+m"(*a)                                                                       \
              : [p] "r"(static_cast<void*>(a->data())), [lo] "r"(lo), [hi] "r"(hi)             \
              : __VA_ARGS__);                                                                  \
  } while (false)
/// The push of a line of N + 1 64-bit elements (LookaheadQueue's positions, oldest first): every
/// element moves down by one and the newest, lo + 2^32 hi, is stored last. Three instructions
/// (VMOV, VLDM, VSTM at one address) where the compiler emits an LDRD and an STRD per element;
/// with Old a fourth, a VMOV of the newest before out of the registers the move loaded (it
/// returns it: the caller needs no second load), else it returns 0. For N of 7 and 8 the
/// registers reach d8/d9, which the caller must save (one VPUSH/VPOP, shared with a step that
/// saves d8 already: P + FirIncrement<10,8> + tail + SMC, 111.2 to 109.2 on M4F with GCC against
/// two addresses and an STRD).
template <bool Old, class T, std::size_t M>
[[nodiscard]] PTP_CLANG_INLINE inline std::uint64_t vfp_push_u64(std::array<T, M>* a, std::uint32_t lo,
                                                                 std::uint32_t hi) noexcept {
  constexpr std::size_t N = M - 1;
  static_assert(sizeof(T) == 8 && N >= 1 && N <= 8, "ptp::detail::vfp_push_u64: 2 to 9 64-bit elements");
  std::uint32_t olo = 0, ohi = 0;
  if constexpr (N == 1)
    PTP_DETAIL_DPUSH("s4, s5", "{d0-d1}", "d1", "{d1-d2}", "s0", "s1", "s2", "s3", "s4", "s5");
  else if constexpr (N == 2)
    PTP_DETAIL_DPUSH("s6, s7", "{d0-d2}", "d2", "{d1-d3}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7");
  else if constexpr (N == 3)
    PTP_DETAIL_DPUSH("s8, s9", "{d0-d3}", "d3", "{d1-d4}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7",
                     "s8", "s9");
  else if constexpr (N == 4)
    PTP_DETAIL_DPUSH("s10, s11", "{d0-d4}", "d4", "{d1-d5}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7",
                     "s8", "s9", "s10", "s11");
  else if constexpr (N == 5)
    PTP_DETAIL_DPUSH("s12, s13", "{d0-d5}", "d5", "{d1-d6}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7",
                     "s8", "s9", "s10", "s11", "s12", "s13");
  else if constexpr (N == 6)
    PTP_DETAIL_DPUSH("s14, s15", "{d0-d6}", "d6", "{d1-d7}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7",
                     "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15");
  else if constexpr (N == 7)
    PTP_DETAIL_DPUSH("s16, s17", "{d0-d7}", "d7", "{d1-d8}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7",
                     "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17");
  else
    PTP_DETAIL_DPUSH("s18, s19", "{d0-d8}", "d8", "{d1-d9}", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7",
                     "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17", "s18", "s19");
  return (static_cast<std::uint64_t>(ohi) << 32) | olo;
}
#undef PTP_DETAIL_DPUSH

}  // namespace ptp::detail
#endif
