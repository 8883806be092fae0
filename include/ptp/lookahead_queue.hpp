// SPDX-License-Identifier: MIT
// ptp/lookahead_queue.hpp — the reference window of the look-ahead FIR (eq. 13).
//
// The reference generator runs `Future` samples ahead: each sample it pushes x_r(k + Future),
// and the window holds x_r(k - Past + 1) ... x_r(k + Future). at(j) reads x_r(k + j) for
// j in [-(Past - 1), Future]; current() is x_r(k). Past the end of a trajectory the generator
// keeps pushing its final value, or calls hold(): the window then holds the final value too.
// Underflow cannot happen: prime() fills the whole window with the start value (rest).
// Storage: a ShiftLine for a window of at most shift_line_max_bytes (32: the 7-tap window of
// float or Q15.16), else a MirroredRing. Either way the FIR reads its window as one contiguous
// array (no wrap, no branch per tap); data() gives that array, oldest first.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstddef>
#include <type_traits>

#include "mirrored_ring.hpp"
#include "scalar.hpp"
#include "shift_line.hpp"

namespace ptp {

template <Scalar T, std::size_t Past, std::size_t Future>
class LookaheadQueue {
  static_assert(Past >= 1, "ptp::LookaheadQueue: Past must be >= 1 (it includes the current sample)");

 public:
  static constexpr std::size_t past = Past;
  static constexpr std::size_t future = Future;
  static constexpr std::size_t size = Past + Future;

  constexpr LookaheadQueue() noexcept { prime(T{}); }
  /// Fill the whole window with x0: the axis at rest at x0.
  constexpr void prime(T x0) noexcept { buf_.fill(safe_input(x0)); }
  constexpr void reset() noexcept { prime(T{}); }
  /// Push x_r(k + Future) for the new sample k (the oldest sample drops out).
  void push(T x_ahead) noexcept { buf_.push(safe_input(x_ahead)); }  // bounded: see safe_limit
  /// No new reference this sample: repeat the newest value (hold at the trajectory's end).
  void hold() noexcept { buf_.push(buf_.newest()); }

  /// x_r(k + j) for j in [-(Past-1), Future]; out-of-range j clamps to the window's ends.
  [[nodiscard]] T at(int j) const noexcept {
    const int i = j + static_cast<int>(Past) - 1;  // index from the oldest
    return buf_.from_oldest(i < 0 ? 0u : static_cast<std::size_t>(i));
  }
  [[nodiscard]] T current() const noexcept { return at(0); }
  /// Window element i from the oldest: x_r(k - Past + 1 + i), i in [0, size); clamped.
  [[nodiscard]] T window(std::size_t i) const noexcept { return buf_.from_oldest(i); }
  /// The whole window, oldest first, contiguous (size elements).
  [[nodiscard]] const T* data() const noexcept { return buf_.window(); }

 private:
  using Line = std::conditional_t<((Past + Future) * sizeof(T) <= shift_line_max_bytes),
                                  ShiftLine<T, Past + Future>, MirroredRing<T, Past + Future>>;
  Line buf_{};
};

}  // namespace ptp
