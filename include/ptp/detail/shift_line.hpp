// SPDX-License-Identifier: MIT
// ptp/shift_line.hpp — a short delay line that moves its elements on every push.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "block_moves.hpp"

namespace ptp {

/// Windows up to this many bytes are stored as a ShiftLine, longer ones as a MirroredRing: on
/// the Cortex-M cores a 7-tap float window moves in fewer instructions than the ring's
/// bookkeeping, an 18-tap one does not (docs/benchmarks.md) ...
inline constexpr std::size_t shift_line_max_bytes = 32;
/// ... except a float window on a core with an FPU's block moves (block_moves.hpp), which moves
/// in blocks of 8 floats, two instructions each: up to this many floats it is a ShiftLine too.
#if defined(PTP_BLOCK_MOVES)
inline constexpr std::size_t shift_line_max_floats = 33;
#else
inline constexpr std::size_t shift_line_max_floats = 0;
#endif
/// Whether a window of N elements of T is a ShiftLine (else a MirroredRing).
template <class T, std::size_t N>
inline constexpr bool use_shift_line = N * sizeof(T) <= shift_line_max_bytes ||
                                       (std::is_same_v<T, float> && N <= shift_line_max_floats);

/// A delay line of exactly N elements kept oldest first at fixed addresses: push moves every
/// element down by one. The same interface as MirroredRing. For a short window this is the
/// cheaper store: N - 1 moves whose loads the compiler shares with the FIR that reads the window
/// next (the loaded values are the taps' inputs), against the ring's head arithmetic, two stores
/// and a wrap, and the window's address is a constant. LookaheadQueue picks it for windows of at
/// most shift_line_max_bytes.
template <class T, std::size_t N>
class ShiftLine {
  static_assert(N > 0, "ptp::ShiftLine: capacity N must be at least 1");

 public:
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }
  /// Every element = v (a delay line at rest).
  constexpr void fill(const T& v) noexcept { data_.fill(v); }
  /// Drop the oldest element, append v as the newest.
  constexpr void push(const T& v) noexcept {
#if defined(PTP_BLOCK_MOVES)
    if constexpr (std::is_same_v<T, float> && N >= 4 && N <= 8) {
      if (!std::is_constant_evaluated()) {
        detail::vfp_shift_push(&data_, v);  // one block load and one block store
        return;
      }
    } else if constexpr (std::is_same_v<T, float> && N >= 9 && N <= shift_line_max_floats) {
      if (!std::is_constant_evaluated()) {
        detail::vfp_shift_push_long(&data_, v);  // blocks of 8: two instructions each
        return;
      }
    }
#endif
#if defined(__ARM_FEATURE_UNALIGNED) || defined(__x86_64__) || defined(__i386__) || defined(__aarch64__)
    // (word loads and stores at halfword addresses: not on ARMv6-M, where they fault)
    if constexpr (sizeof(T) < 4 && std::is_trivially_copyable_v<T>) {
      if (!std::is_constant_evaluated()) {
        // Halfword elements move as words, half the instructions of moving them one by one:
        // all loads into a local, then all stores (both copies are inlined; memmove is a call).
        constexpr std::size_t bytes = (N - 1) * sizeof(T), words = bytes / 4;
        auto* base = static_cast<unsigned char*>(static_cast<void*>(data_.data()));  // T's bytes
        std::array<std::uint32_t, words + 1> w{};
        [&]<std::size_t... I>(std::index_sequence<I...>) {
          (__builtin_memcpy(&w[I], base + sizeof(T) + 4 * I, 4), ...);
          if constexpr (bytes % 4 != 0) __builtin_memcpy(&w[words], base + sizeof(T) + 4 * words, bytes % 4);
          (__builtin_memcpy(base + 4 * I, &w[I], 4), ...);
          if constexpr (bytes % 4 != 0) __builtin_memcpy(base + 4 * words, &w[words], bytes % 4);
        }
        (std::make_index_sequence<words>{});
        data_[N - 1] = v;
        return;
      }
    }
#endif
    // Unrolled by a fold, in increasing index order (each element is read before it is
    // overwritten); a loop could become a call to memmove.
    [this]<std::size_t... I>(std::index_sequence<I...>) { ((data_[I] = data_[I + 1]), ...); }
    (std::make_index_sequence<N - 1>{});
    data_[N - 1] = v;
  }
  /// i-th element from the oldest, i in [0, N): clamped to N - 1 (never out of bounds).
  [[nodiscard]] constexpr T from_oldest(std::size_t i) const noexcept { return data_[i < N ? i : N - 1]; }
  /// The N elements oldest first, contiguous: window()[i] for i in [0, N).
  [[nodiscard]] constexpr const T* window() const noexcept { return data_.data(); }
  [[nodiscard]] constexpr T newest() const noexcept { return data_[N - 1]; }

 private:
  std::array<T, N> data_{};
};

}  // namespace ptp
