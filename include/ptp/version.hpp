// SPDX-License-Identifier: MIT
// ptp/version.hpp — the library version, the language check every ptp header starts with, and
// the one compiler-specific inlining macro.
//
// Every public header includes this one first, so a build with a standard older than C++20 stops
// at one clear #error instead of hundreds of errors from <span> and concepts further down.
// The version matches project(ptp VERSION ...) in CMakeLists.txt (the configure checks it).
#pragma once

#if !defined(__cplusplus) || __cplusplus < 202002L
#error "ptp needs C++20: compile with -std=c++20 (CMake: target_link_libraries(app ptp::ptp) sets it)"
#include <ptp_stops_here_without_cpp20>  // a missing header is fatal: nothing after the #error
#endif

// macros, not constants: #if comparisons in the user's code need them
#define PTP_VERSION_MAJOR 0  // NOLINT(cppcoreguidelines-macro-usage)
#define PTP_VERSION_MINOR 1  // NOLINT(cppcoreguidelines-macro-usage)
#define PTP_VERSION_PATCH 0  // NOLINT(cppcoreguidelines-macro-usage)
/// MAJOR * 10000 + MINOR * 100 + PATCH, for #if comparisons.
#define PTP_VERSION (PTP_VERSION_MAJOR * 10000 + PTP_VERSION_MINOR * 100 + PTP_VERSION_PATCH)

// A hot step's helper that stays out of line with Clang 14 where GCC 12 inlines it: one with a
// second caller (SlidingMode::term for step() and output(), the notch's step_bounded for its own
// step() and NctfController's), and detail/block_moves.hpp's loads. Forced for Clang only: forcing it
// for GCC measured worse on M4F (P + Fir<3,4> + SMC 70.2 instructions against 69.5 for the SMC,
// 67.4 against 58.5 for the block loads; docs/benchmarks.md).
#if defined(__clang__)
#define PTP_CLANG_INLINE [[gnu::always_inline]]
#else
#define PTP_CLANG_INLINE
#endif

namespace ptp {
inline constexpr int version_major = PTP_VERSION_MAJOR;
inline constexpr int version_minor = PTP_VERSION_MINOR;
inline constexpr int version_patch = PTP_VERSION_PATCH;
}  // namespace ptp
