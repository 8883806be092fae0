// SPDX-License-Identifier: MIT
// ptp/core/ring_buffer.hpp — fixed-capacity FIFO ring buffer on std::array.
//
// The storage behind the ILC cycle memory, the FIR delay line and the look-ahead queue.
// Capacity is a template parameter; nothing allocates. Elements are addressed relative to the
// oldest (`from_oldest(0)` is the next to pop) or to the newest (`from_newest(0)` is the last
// pushed). Out-of-range indices never read out of bounds: they clamp to the nearest valid
// element (an empty buffer yields T{}), which is also what the look-ahead queue wants when it
// holds a trajectory's final value. `valid_*` tells whether an index was in range.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>

namespace ptp {

template <class T, std::size_t N>
class RingBuffer {
  static_assert(N > 0, "ptp::RingBuffer: capacity N must be at least 1");

 public:
  using value_type = T;

  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  [[nodiscard]] constexpr bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] constexpr bool full() const noexcept { return size_ == N; }

  constexpr void clear() noexcept {
    head_ = 0;
    size_ = 0;
  }
  /// Make the buffer full with every element equal to v (e.g. a delay line at rest).
  constexpr void fill(const T& v) noexcept {
    data_.fill(v);
    head_ = 0;
    size_ = N;
  }

  /// Append v; refused (returns false, buffer unchanged) when full.
  constexpr bool push(const T& v) noexcept {
    if (full()) return false;
    data_[wrap(head_ + size_)] = v;
    ++size_;
    return true;
  }
  /// Append v; when full the oldest element is dropped (a delay line).
  constexpr void push_overwrite(const T& v) noexcept {
    if (full()) {
      data_[head_] = v;
      head_ = wrap(head_ + 1);
    } else {
      data_[wrap(head_ + size_)] = v;
      ++size_;
    }
  }
  /// Remove the oldest element into out; false (out unchanged) when empty.
  constexpr bool pop(T& out) noexcept {
    if (empty()) return false;
    out = data_[head_];
    head_ = wrap(head_ + 1);
    --size_;
    return true;
  }

  [[nodiscard]] constexpr bool valid_index(std::size_t i) const noexcept { return i < size_; }

  /// i-th element counted from the oldest (0 = oldest); clamped, T{} when empty.
  [[nodiscard]] constexpr T from_oldest(std::size_t i) const noexcept {
    return empty() ? T{} : data_[physical(clamp_index(i))];
  }
  /// i-th element counted from the newest (0 = newest); clamped, T{} when empty.
  [[nodiscard]] constexpr T from_newest(std::size_t i) const noexcept {
    return empty() ? T{} : data_[physical(size_ - 1 - clamp_index(i))];
  }
  /// Writable i-th element from the oldest, clamped. On an empty buffer: a scratch slot that
  /// is not part of the contents (writing it changes nothing visible).
  [[nodiscard]] constexpr T& ref_from_oldest(std::size_t i) noexcept {
    if (empty()) {
      scratch_ = T{};
      return scratch_;
    }
    return data_[physical(clamp_index(i))];
  }

  [[nodiscard]] constexpr T oldest() const noexcept { return from_oldest(0); }
  [[nodiscard]] constexpr T newest() const noexcept { return from_newest(0); }

 private:
  static constexpr std::size_t wrap(std::size_t i) noexcept { return i >= N ? i - N : i; }
  constexpr std::size_t clamp_index(std::size_t i) const noexcept { return i < size_ ? i : size_ - 1; }
  constexpr std::size_t physical(std::size_t logical) const noexcept {
    return wrap(head_ + logical);  // head_ < N and logical < N: one conditional subtract
  }

  std::array<T, N> data_{};
  std::size_t head_{0};
  std::size_t size_{0};
  T scratch_{};
};

}  // namespace ptp
