// SPDX-License-Identifier: MIT
// ptp/runtime/log_ring.hpp — an allocation-free log recorder for the control interrupt: a fixed ring of
// fixed-size records, filled by the interrupt (one producer), drained by the main loop (one
// consumer), for example into ptp::log::encode frames on a UART.
//
//   ptp::LogRing<Sample, 256> g_log;            // Sample: any trivially copyable record
//   // interrupt:  (void)g_log.push({t, u, x});  // false when full: the record is dropped, counted
//   // main loop:  Sample s; while (g_log.pop(s)) send(s);
//
// Two 32-bit indices, each written by one side only, with atomic loads and stores (no
// read-modify-write): lock-free on every Cortex-M, ARMv6-M included. A full ring drops the new
// record, never an old one, and counts it (dropped()): the consumer sees the gap in the frame
// sequence numbers. push() and pop() are O(sizeof(Record)).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "../detail/atomic_word.hpp"

namespace ptp {

template <class Record, std::size_t N>
class LogRing {
  static_assert(std::is_trivially_copyable_v<Record>, "ptp::LogRing: records must be trivially copyable");
  static_assert(N >= 2 && N < 0x80000000u, "ptp::LogRing: 2 <= N < 2^31");

 public:
  static constexpr std::size_t capacity = N;

  /// The producer (interrupt): false when the ring is full (the record is dropped and counted).
  bool push(const Record& r) noexcept {
    const std::uint32_t head = detail::atomic_load(head_, std::memory_order_relaxed);
    if (head - detail::atomic_load(tail_, std::memory_order_acquire) >= N) {
      detail::atomic_store(dropped_, detail::atomic_load(dropped_, std::memory_order_relaxed) + 1u,
                           std::memory_order_relaxed);
      return false;
    }
    slots_[head % N] = r;
    detail::atomic_store(head_, head + 1u, std::memory_order_release);
    return true;
  }
  /// The consumer (main loop): false when empty.
  bool pop(Record& out) noexcept {
    const std::uint32_t tail = detail::atomic_load(tail_, std::memory_order_relaxed);
    if (detail::atomic_load(head_, std::memory_order_acquire) == tail) return false;
    out = slots_[tail % N];
    detail::atomic_store(tail_, tail + 1u, std::memory_order_release);
    return true;
  }
  [[nodiscard]] std::size_t size() const noexcept {
    return static_cast<std::size_t>(detail::atomic_load(head_, std::memory_order_acquire) -
                                    detail::atomic_load(tail_, std::memory_order_acquire));
  }
  /// Records refused because the ring was full (written by the producer).
  [[nodiscard]] std::uint32_t dropped() const noexcept {
    return detail::atomic_load(dropped_, std::memory_order_relaxed);
  }

 private:
  std::array<Record, N> slots_{};
  // each written by one side, read atomically by both (detail/atomic_word.hpp)
  std::uint32_t head_{0};     // producer: records written
  std::uint32_t tail_{0};     // consumer: records read
  std::uint32_t dropped_{0};  // producer
};

}  // namespace ptp
