// SPDX-License-Identifier: MIT
// ptp/atomic_word.hpp — 32-bit atomic loads and stores of a plain word, on every core and compiler.
//
// The hand-overs between the control interrupt and the main loop (Mailbox, LogRing, the ILC's
// background update) need only this: an aligned 32-bit load or store that is single-copy atomic,
// ordered as the C++ memory order asks. Each word has one writer, so no read-modify-write is
// needed, and none is offered.
//
// On every Cortex-M an aligned LDR/STR is single-copy atomic, and DMB orders it; GCC inlines
// std::atomic_ref's loads and stores as exactly that, on ARMv6-M too. Clang 14 does not on
// ARMv6-M: it calls __atomic_load_4 / __atomic_store_4, which a bare-metal link does not have
// (no libatomic). There the loads and stores are written here, as GCC emits them: a relaxed one
// is a plain volatile access; acquire is LDR then DMB; release is DMB then STR; seq_cst adds a
// DMB after the store. Everywhere else std::atomic_ref. The firmware tests build Mailbox, LogRing
// and the ILC's hand-over for every core and compiler: an __atomic_* call would fail their link.
//
// Interrupt and thread level alike (these are the primitives the hand-overs are made of).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <atomic>
#include <cstdint>

namespace ptp::detail {

#if defined(__clang__) && defined(__ARM_ARCH_6M__)
inline void dmb() noexcept { __asm__ volatile("dmb" ::: "memory"); }
[[nodiscard]] inline std::uint32_t atomic_load(const std::uint32_t& w, std::memory_order o) noexcept {
  const std::uint32_t v = *static_cast<const volatile std::uint32_t*>(&w);
  if (o != std::memory_order_relaxed) dmb();
  return v;
}
inline void atomic_store(std::uint32_t& w, std::uint32_t v, std::memory_order o) noexcept {
  if (o != std::memory_order_relaxed) dmb();
  *static_cast<volatile std::uint32_t*>(&w) = v;
  if (o == std::memory_order_seq_cst) dmb();
}
#else
[[nodiscard]] inline std::uint32_t atomic_load(const std::uint32_t& w, std::memory_order o) noexcept {
  // C++20's atomic_ref needs a non-const referent; a load does not write it
  auto& m = const_cast<std::uint32_t&>(w);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  return std::atomic_ref<std::uint32_t>(m).load(o);
}
inline void atomic_store(std::uint32_t& w, std::uint32_t v, std::memory_order o) noexcept {
  std::atomic_ref<std::uint32_t>(w).store(v, o);
}
#endif

}  // namespace ptp::detail
