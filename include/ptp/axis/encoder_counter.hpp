// SPDX-License-Identifier: MIT
// ptp/axis/encoder_counter.hpp — a 16-bit or 32-bit hardware counter extended without loss.
//
// An incremental encoder's timer (an STM32 TIMx in encoder mode, a quadrature decoder) counts
// modulo 2^16 or 2^32. EncoderCounter<Raw> adds each reading's change, taken modulo the counter's
// width, to a 64-bit count: nothing is lost as long as the axis moves less than half a counter
// turn between two readings (2^15 counts for a 16-bit counter: read it at least that often, e.g.
// in every control sample). The count never wraps (2^63 counts); position() gives it as a
// ptp::Position (modulo 2^32 counts, all that the blocks need: they take differences).
//
// Interrupt: update() and the accessors (integer adds); reset() too.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstdint>
#include <type_traits>

#include "position.hpp"

namespace ptp {

template <class Raw>
class EncoderCounter {
  static_assert(std::is_same_v<Raw, std::uint16_t> || std::is_same_v<Raw, std::uint32_t>,
                "ptp::EncoderCounter: Raw is std::uint16_t or std::uint32_t (the hardware counter's width)");
  using Step = std::make_signed_t<Raw>;

 public:
  /// Half a counter turn: the most the axis may move between two readings.
  static constexpr std::uint32_t half_turn = std::uint32_t{1} << (8 * sizeof(Raw) - 1);

  constexpr EncoderCounter() noexcept = default;
  /// The hardware counter reads `raw` where the axis is at count `at`.
  constexpr void reset(Raw raw, std::int64_t at = 0) noexcept {
    last_ = raw;
    count_ = at;
  }
  /// Take a reading of the hardware counter; returns the extended position.
  constexpr Position update(Raw raw) noexcept {
    // the change modulo the counter's width, as a signed step (C++20 defines the conversion)
    const auto step = static_cast<Step>(static_cast<Raw>(raw - last_));
    last_ = raw;
    count_ += step;
    return position();
  }
  [[nodiscard]] constexpr Position position() const noexcept { return Position::from_counts(count_); }
  /// The extended count (64 bits: never wraps).
  [[nodiscard]] constexpr std::int64_t count() const noexcept { return count_; }
  /// The last hardware reading.
  [[nodiscard]] constexpr Raw raw() const noexcept { return last_; }

 private:
  std::int64_t count_{0};
  Raw last_{0};
};

}  // namespace ptp
