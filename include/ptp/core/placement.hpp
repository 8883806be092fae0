// SPDX-License-Identifier: MIT
// ptp/core/placement.hpp — opt-in placement of the hot control step in RAM or a tightly coupled memory.
//
// Flash with wait states (and a cache that a large ISR can evict) makes the control step's time
// vary; firmware projects run their control interrupt from SRAM or ITCM instead. Mark the
// function that runs the step (the ISR, or the function it calls) with PTP_HOT:
//
//   PTP_HOT void TIM2_IRQHandler() { u = loop.step(queue, read_position()); ... }
//
// and build with -DPTP_HOT_SECTION='".ramfunc"' (or the section of your TCM). Without the
// definition PTP_HOT expands to nothing. The section must be copied from flash to RAM at start
// up (and PTP_HOT_SECTION".cold", the blocks' rare paths); with the usual startup that copies
// .data, one line in the .data output section of the linker script does it:
//
//   .data : { ... *(.data*) *(.ramfunc*) ... } > RAM AT> FLASH
//
// (cmake/target/sections.ld). The linker inserts a long-branch veneer (GNU ld) or thunk (LLD)
// for calls between flash and RAM. The marked function is `flatten`: with GCC every call in it
// whose body the compiler sees (all of ptp's block steps) is inlined, recursively, so the whole
// step moves to RAM; what it cannot inline (the soft-float or 64-bit library routines on M0+/M3)
// stays in flash. Clang 14's flatten inlines only the calls written in the marked function itself,
// so with Clang larger block steps can stay in flash. Nothing in include/ptp is placed by itself,
// except the blocks' rare paths (PTP_COLD: a saturation's report), which follow PTP_HOT_SECTION.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#if defined(PTP_HOT_SECTION)
#define PTP_HOT __attribute__((section(PTP_HOT_SECTION), noinline, flatten))
#else
#define PTP_HOT
#endif

// A block's rare path called from its step (detail::report_saturated): out of line and cold, in
// the hot section when there is one, so that a step placed in RAM reaches no flash on a fault
// either: PTP_HOT_SECTION".cold" (an inline function's section cannot be the one of the marked
// non-inline function; `*(.ramfunc*)` in the linker script takes both). GCC: noipa as well, or
// an IPA-SRA clone of the function drops the section.
#if defined(PTP_HOT_SECTION) && defined(__clang__)
#define PTP_COLD __attribute__((section(PTP_HOT_SECTION ".cold"), noinline, cold))
#elif defined(PTP_HOT_SECTION)
#define PTP_COLD __attribute__((section(PTP_HOT_SECTION ".cold"), noinline, noipa, cold))
#else
#define PTP_COLD __attribute__((noinline, cold))
#endif
