// SPDX-License-Identifier: MIT
// ptp/loop/lookahead_queue.hpp — the reference around the current sample, as the blocks see it.
//
// The reference generator runs `Future` samples ahead: each sample it pushes the absolute
// position x_r(k + Future) (ptp::Position, integer counts). The queue keeps
//   - the reference's increments d(k + j) = x_r(k + j) - x_r(k + j - 1) in the loop's scalar T,
//     for j in [-(Past - 2), Future]: Past + Future - 1 of them, formed exactly in integers and
//     converted once (CountScale), contiguous, oldest first (increments()): what the look-ahead
//     FIRs, the tail, the friction and ripple terms and the reference rate read;
//   - the absolute positions x_r(k) ... x_r(k + Future) (position(j)): the error's reference
//     (error(x) = x_r(k) - x, exact, then converted) and the ripple table's phase.
// Nothing the blocks read depends on where the axis is. The window spans Past + Future
// positions x_r(k - Past + 1) ... x_r(k + Future), as eq. 13 reads them.
//
// An increment that T cannot hold (a fixed-point T: more than max() units per sample) saturates
// and is reported: push() returns out_of_range, the error hook hears it, saturations() counts it.
// Storage: a ShiftLine for at most shift_line_max_bytes of increments (the 7-tap window of float
// or Q15.16; a float window of up to 33 on an FPU with block moves), else a MirroredRing. The Future + 1
// positions: a line shifted on each push for a look-ahead of at most 8 samples with an FPU's block moves (two
// instructions: VLDM and VSTM of the 64-bit words through d0..d7), of 4 without, else a ring.
//
// Interrupt: prime(), push(), hold() and every accessor. set_params: thread level, at rest.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "../axis/position.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../detail/block_moves.hpp"
#include "../detail/mirrored_ring.hpp"
#include "../detail/shift_line.hpp"

namespace ptp {

namespace detail {
struct NoIncrements {  // a window of one position (Past 1, Future 0) has no increment
  static constexpr void fill(int) noexcept {}
};
}  // namespace detail

template <Scalar T, std::size_t Past, std::size_t Future, Units U = Units::counts>
class LookaheadQueue {
  static_assert(Past >= 1, "ptp::LookaheadQueue: Past must be >= 1 (it includes the current sample)");
  static_assert(Future <= 1024, "ptp::LookaheadQueue: a look-ahead of at most 1024 samples");

 public:
  static constexpr std::size_t past = Past;
  static constexpr std::size_t future = Future;
  static constexpr std::size_t size = Past + Future;        ///< positions in the window
  static constexpr std::size_t increment_count = size - 1;  ///< increments in the window
  static constexpr Units units = U;
  using Scale = CountScale<T, U>;
  using Params = CountScaleParams;

  constexpr LookaheadQueue() noexcept { prime(Position{}); }
  /// The count-to-unit scale (Units::scaled; Units::counts takes 1 only). Thread level; the queue
  /// is re-primed at its current reference x_r(k): call it at rest.
  /// Thread level only: validation and conversions in double.
  constexpr Status set_params(const Params& p) noexcept {
    const Status s = scale_.set_params(p);
    if (is_usable(s)) prime(current());
    return s;
  }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return scale_.last_error(); }
  [[nodiscard]] constexpr const Scale& scale() const noexcept { return scale_; }

  /// The axis at rest at x0: every position x0, every increment 0.
  constexpr void prime(Position x0) noexcept {
    if constexpr (increment_count > 0) inc_.fill(T{});
    pos_.fill(x0);
    head_ = 0;
  }
  constexpr void reset() noexcept { prime(Position{}); }
  /// Push x_r(k + Future) for the new sample k (the oldest sample drops out). out_of_range when T
  /// cannot hold the increment (stored saturated, reported).
  PTP_CLANG_INLINE constexpr Status push(Position x_ahead) noexcept {
    bool sat = false;
    const Position before = store_returning_newest(x_ahead);
    // the increment's conversion in other float registers than the error's (position.hpp)
    if constexpr (increment_count > 0) inc_.push(scale_.template to_units<6>(x_ahead - before, sat));
    if (sat) [[unlikely]]
      return detail::report_saturated(saturations_, "LookaheadQueue::push", "increment");
    return Status::ok;
  }
  /// No new reference this sample: repeat the newest position (hold at the trajectory's end).
  constexpr void hold() noexcept {
    store(newest());
    if constexpr (increment_count > 0) inc_.push(T{});
  }

  /// d(k + j) = x_r(k + j) - x_r(k + j - 1) for j in [-(Past - 2), Future]; clamped to the window.
  [[nodiscard]] constexpr T increment(int j) const noexcept {
    if constexpr (increment_count == 0) {
      (void)j;
      return T{};
    } else {
      const int i = j + static_cast<int>(Past) - 2;  // index from the oldest
      return inc_.from_oldest(i < 0 ? 0u : static_cast<std::size_t>(i));
    }
  }
  /// The increments oldest first, contiguous: d(k - Past + 2) ... d(k + Future).
  [[nodiscard]] constexpr const T* increments() const noexcept requires(increment_count > 0) {
    return inc_.window();
  }
  /// x_r(k + j) for j in [0, Future] (clamped).
  [[nodiscard]] constexpr Position position(std::size_t j) const noexcept {
    const std::size_t i = j < Future ? j : Future;
    if constexpr (shifted)
      return pos_[i];
    else
      return pos_[(head_ - (Future - i)) & mask];
  }
  /// x_r(k).
  [[nodiscard]] constexpr Position current() const noexcept {
    if constexpr (shifted)
      return pos_[0];
    else
      return pos_[(head_ - Future) & mask];
  }
  /// x_r(k + Future), the last pushed.
  [[nodiscard]] constexpr Position newest() const noexcept {
    if constexpr (shifted)
      return pos_[Future];
    else
      return pos_[head_];
  }
  /// e = x_r(k) - x in the loop's position unit; `saturated` is set when T cannot hold it.
  [[nodiscard]] constexpr T error(Position x, bool& saturated) const noexcept {
    return scale_.to_units(current() - x, saturated);
  }
  /// Any displacement in the loop's position unit, by this queue's scale.
  [[nodiscard]] constexpr T to_units(Displacement d, bool& saturated) const noexcept {
    return scale_.to_units(d, saturated);
  }
  /// Pushes whose increment T could not hold.
  [[nodiscard]] constexpr std::uint32_t saturations() const noexcept { return saturations_; }

 private:
  // the positions x_r(k) ... x_r(k + Future): oldest first at fixed addresses (shifted), or a
  // ring of a power of two whose head is the newest
#if defined(PTP_BLOCK_MOVES)
  static constexpr bool shifted = Future <= 8;
#else
  static constexpr bool shifted = Future <= 4;
#endif
  static constexpr std::size_t ring = shifted ? Future + 1 : std::bit_ceil(Future + 1);
  static constexpr std::size_t mask = ring - 1;
  constexpr void store(Position x) noexcept {
    if constexpr (!shifted) {
      head_ = (head_ + 1) & mask;
      pos_[head_] = x;
    } else {
      if constexpr (Future > 0) {
#if defined(PTP_BLOCK_MOVES)
        if (!std::is_constant_evaluated()) {
          (void)detail::vfp_push_u64<false>(&pos_, static_cast<std::uint32_t>(x.raw()),
                                            static_cast<std::uint32_t>(x.raw() >> 32));
          return;
        }
#endif
        [this]<std::size_t... I>(std::index_sequence<I...>) { ((pos_[I] = pos_[I + 1]), ...); }
        (std::make_index_sequence<Future>{});
      }
      pos_[Future] = x;
    }
  }
  // store(x), returning the newest before it (loaded before the positions move). With GCC 12 on
  // an FPU with block moves and a look-ahead of 1 to 6, it comes out of the registers the move
  // loads (detail::vfp_push_u64<true>): one VMOV for two loads (P + Fir<3,4> + SMC 62.4 -> 60.4 on
  // M4F). Not from 7 (the line reaches d8: GCC then copies a pair away, ours 109.2 -> 111.2) nor
  // with Clang 14 (one more instruction in each kernel it serves).
  constexpr Position store_returning_newest(Position x) noexcept {
#if defined(PTP_BLOCK_MOVES) && !defined(__clang__)
    if constexpr (shifted && Future > 0 && Future <= 6) {
      if (!std::is_constant_evaluated())
        return Position::from_raw(detail::vfp_push_u64<true>(&pos_, static_cast<std::uint32_t>(x.raw()),
                                                             static_cast<std::uint32_t>(x.raw() >> 32)));
    }
#endif
    const Position before = newest();
    store(x);
    return before;
  }
  using Line =
      std::conditional_t<increment_count == 0, detail::NoIncrements,
                         std::conditional_t<use_shift_line<T, increment_count>,
                                            ShiftLine<T, (increment_count > 0 ? increment_count : 1)>,
                                            MirroredRing<T, (increment_count > 0 ? increment_count : 1)>>>;
  [[no_unique_address]] Line inc_{};
  std::array<Position, ring> pos_{};
  std::uint32_t head_{0};  // the ring's newest (a ring only)
  Scale scale_{};
  std::uint32_t saturations_{0};
};

}  // namespace ptp
