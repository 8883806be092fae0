// SPDX-License-Identifier: MIT
// ptp/mirrored_ring.hpp — a ring whose every window is contiguous (FIR delay lines).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>

namespace ptp {

/// A ring of exactly N elements whose every window of N consecutive elements is contiguous:
/// each element is stored twice (at i and i + N), so window(i) = data[head + i] with no wrap and
/// no branch — the classic mirrored (double-mapped) ring, as CMSIS-DSP FIR state buffers do.
/// Twice the memory of RingBuffer, for a delay line read many times per sample (FIR windows).
template <class T, std::size_t N>
class MirroredRing {
  static_assert(N > 0, "ptp::MirroredRing: capacity N must be at least 1");

 public:
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }
  /// Every element = v (a delay line at rest).
  constexpr void fill(const T& v) noexcept {
    data_.fill(v);
    head_ = 0;
  }
  /// Drop the oldest element, append v as the newest.
  constexpr void push(const T& v) noexcept {
    T* p = data_.data() + head_;
    p[0] = v;
    p[N] = v;
    const std::size_t h = head_ + 1;
    head_ = h < N ? h : 0;  // branch-free wrap
  }
  /// i-th element from the oldest, i in [0, N): clamped to N - 1 (never out of bounds).
  [[nodiscard]] constexpr T from_oldest(std::size_t i) const noexcept {
    return data_[head_ + (i < N ? i : N - 1)];
  }
  /// The N elements oldest first, contiguous: window()[i] for i in [0, N).
  [[nodiscard]] constexpr const T* window() const noexcept { return data_.data() + head_; }
  [[nodiscard]] constexpr T newest() const noexcept { return data_[head_ + N - 1]; }

 private:
  std::array<T, 2 * N> data_{};
  std::size_t head_{0};
};

}  // namespace ptp
