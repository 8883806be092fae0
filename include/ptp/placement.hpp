// SPDX-License-Identifier: MIT
// ptp/placement.hpp — opt-in placement of the hot control step in RAM or a tightly coupled memory.
//
// Flash with wait states (and a cache that a large ISR can evict) makes the control step's time
// vary; firmware projects run their control interrupt from SRAM or ITCM instead. Mark the
// function that runs the step (the ISR, or the function it calls) with PTP_HOT:
//
//   PTP_HOT void TIM2_IRQHandler() { u = loop.step(queue, read_position()); ... }
//
// and build with -DPTP_HOT_SECTION='".ramfunc"' (or the section of your TCM). Without the
// definition PTP_HOT expands to nothing. The section must be copied from flash to RAM at start
// up; with the usual startup that copies .data, one line in the .data output section of the
// linker script does it:
//
//   .data : { ... *(.data*) *(.ramfunc*) ... } > RAM AT> FLASH
//
// (cmake/target/sections.ld). The linker inserts a long-branch veneer (GNU ld) or thunk (LLD)
// for calls between flash and RAM. The marked function is `flatten`: with GCC every call in it
// whose body the compiler sees (all of ptp's block steps) is inlined, recursively, so the whole
// step moves to RAM; what it cannot inline (the soft-float or 64-bit library routines on M0+/M3)
// stays in flash. Clang 14's flatten inlines only the calls written in the marked function itself,
// so with Clang larger block steps can stay in flash. Nothing in include/ptp is placed by itself.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#if defined(PTP_HOT_SECTION)
#define PTP_HOT __attribute__((section(PTP_HOT_SECTION), noinline, flatten))
#else
#define PTP_HOT
#endif
