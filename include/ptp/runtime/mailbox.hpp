// SPDX-License-Identifier: MIT
// ptp/runtime/mailbox.hpp — hand a new coefficient set from the main loop to the control interrupt.
//
// The main loop (the one writer) prepares a set, with any design math it needs, and publishes it;
// the control interrupt (the one reader) takes it at a sample boundary and adopts it. The reader
// only ever sees a complete set: the one last published, never a mix of an old and a new one.
//
//   ptp::Mailbox<ptp::PiFreeze<float>::Coefficients> g_gains;
//   // main loop                                     // control interrupt, once per sample
//   staging.set_params(p);      // design math        ptp::PiFreeze<float>::Coefficients c;
//   g_gains.stage() = staging.coefficients();         if (g_gains.take(c)) pi.adopt(c);
//   g_gains.publish();                                u = pi.step(x);
//
// How: two slots and a publish counter. The writer fills the slot the reader does not use, then
// one release store of the counter makes it current; the reader copies the current slot and
// checks the counter again. In the intended use (a single core, the reader an interrupt that
// preempts the writer, never the other way round) the writer cannot run while the reader copies,
// so the check never fails; with a reader that the writer can preempt (an RTOS task, a second
// core) a copy that overlapped two publishes is discarded and retried at the next sample.
//
// Only 32-bit atomic loads and stores are used, no read-modify-write: on every Cortex-M and with
// GCC and Clang they are a plain ldr/str with a dmb, ARMv6-M included (detail/atomic_word.hpp: Clang 14
// would call libatomic there, which bare metal does not have). take() is O(sizeof(V)): one copy.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "../detail/atomic_word.hpp"

namespace ptp {

template <class V>
class Mailbox {
  static_assert(std::is_trivially_copyable_v<V>, "ptp::Mailbox: the set must be trivially copyable");

 public:
  using value_type = V;

  // --- the writer (main loop) ---
  /// The slot to fill before publish(): not the one the reader takes from.
  [[nodiscard]] V& stage() noexcept {
    return slot_[(detail::atomic_load(published_, std::memory_order_relaxed) + 1u) & 1u];
  }
  /// Makes the staged set the current one (one atomic store).
  void publish() noexcept {
    detail::atomic_store(published_, detail::atomic_load(published_, std::memory_order_relaxed) + 1u,
                         std::memory_order_release);
  }
  void publish(const V& v) noexcept {
    stage() = v;
    publish();
  }
  /// How many sets were published (wraps at 2^32; differences stay right).
  [[nodiscard]] std::uint32_t published() const noexcept {
    return detail::atomic_load(published_, std::memory_order_acquire);
  }

  // --- the reader (control interrupt) ---
  /// True when a set newer than the last one taken was copied, complete, into `out`; false (and
  /// `out` untouched) when there is none, or when a copy overlapped two publishes (try again).
  [[nodiscard]] bool take(V& out) noexcept {
    const std::uint32_t g = detail::atomic_load(published_, std::memory_order_acquire);
    if (g == taken_) return false;
    const V copy = slot_[g & 1u];
    const std::uint32_t g2 = detail::atomic_load(published_, std::memory_order_acquire);
    if (g2 - g >= 2u) return false;  // the writer reused this slot during the copy
    out = copy;
    taken_ = g;
    return true;
  }
  /// True when a published set has not been taken yet.
  [[nodiscard]] bool pending() const noexcept {
    return detail::atomic_load(published_, std::memory_order_acquire) != taken_;
  }

 private:
  std::array<V, 2> slot_{};
  std::uint32_t published_{0};  // the writer's; read atomically (detail/atomic_word.hpp)
  std::uint32_t taken_{0};      // the reader's own
};

}  // namespace ptp
