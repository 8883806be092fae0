// SPDX-License-Identifier: MIT
// ptp/core/status.hpp — the result every parameter validation and fallible step returns.
//
// ptp never throws. Fallible calls return a Status; the caller decides what an error means
// (ETL-style): check it, or install an error hook that every `report()` forwards errors to
// (log, trip a safe state, breakpoint). No hook installed: errors are only returned.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstdint>
#include <type_traits>

#include "placement.hpp"

namespace ptp {

/// Numeric values are fixed (they go into logs and over the wire) and grouped in ranges:
/// 0 ok, 0x10-0x3F warnings (the values were accepted), 0x40-0x7F errors (nothing was changed,
/// or a step used its defined safe value). New codes take the next free value of their range.
enum class Status : std::uint8_t {
  ok = 0x00,

  // Warnings: the call succeeded and the values are used, but something deserves a look.
  warn_convergence_bound = 0x10,  ///< ILC gain beyond the model-free eq. 10 bound (may still converge)
  warn_dc_removed = 0x11,      ///< FIR weights with sum w != 0: the DC term x_r sum w is not applied (eq. 16)
  warn_targets_missed = 0x12,  ///< a design's own prediction misses its targets (the best one found)

  // Errors: nothing was changed (parameters) or a defined safe value was used (steps).
  invalid_parameter = 0x40,  ///< a parameter is outside its valid range (sign, zero, NaN, ...)
  inconsistent = 0x41,       ///< parameters are valid alone but not together (e.g. n2*T < tau)
  not_finite = 0x42,         ///< an input was NaN or infinite
  out_of_range = 0x43,       ///< a value beyond what the block or its scalar type can represent
  ill_conditioned = 0x44,    ///< a linear system was singular or too badly conditioned to solve
  not_ready = 0x45,          ///< the block has no valid parameters / not enough data yet
  sensor_fault = 0x46,       ///< a measured value was rejected (NaN, Inf or an absurd jump)
  diverging = 0x47,          ///< a learning loop's error grew; learning was frozen
  buffer_full = 0x48,        ///< a push into a full buffer was refused
};

inline constexpr std::uint8_t status_warning_first = 0x10;
inline constexpr std::uint8_t status_error_first = 0x40;
inline constexpr std::uint8_t status_error_last = 0x7F;

[[nodiscard]] constexpr bool is_ok(Status s) noexcept { return s == Status::ok; }
[[nodiscard]] constexpr bool is_warning(Status s) noexcept {
  const auto v = static_cast<std::uint8_t>(s);
  return v >= status_warning_first && v < status_error_first;
}
/// true for ok and for warnings: the values were accepted.
[[nodiscard]] constexpr bool is_usable(Status s) noexcept { return is_ok(s) || is_warning(s); }
/// Any value outside ok and the warning range counts as an error, even one this header does not
/// name (a corrupted or newer log value is never taken for success).
[[nodiscard]] constexpr bool is_error(Status s) noexcept { return !is_usable(s); }

/// The more severe of two statuses (errors over warnings over ok; first error wins).
[[nodiscard]] constexpr Status worst(Status a, Status b) noexcept {
  if (is_error(a)) return a;
  if (is_error(b)) return b;
  if (is_warning(a)) return a;
  return b;
}

[[nodiscard]] constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::warn_convergence_bound:
      return "warn_convergence_bound";
    case Status::warn_dc_removed:
      return "warn_dc_removed";
    case Status::warn_targets_missed:
      return "warn_targets_missed";
    case Status::invalid_parameter:
      return "invalid_parameter";
    case Status::inconsistent:
      return "inconsistent";
    case Status::not_finite:
      return "not_finite";
    case Status::out_of_range:
      return "out_of_range";
    case Status::ill_conditioned:
      return "ill_conditioned";
    case Status::not_ready:
      return "not_ready";
    case Status::sensor_fault:
      return "sensor_fault";
    case Status::diverging:
      return "diverging";
    case Status::buffer_full:
      return "buffer_full";
  }
  return "unknown";
}

/// What went wrong and where: the status, the block (or function), and for a rejected parameter
/// the field and, in an array field, the element. All strings are static (no allocation).
struct ErrorInfo {
  Status status{Status::ok};
  const char* where{""};  ///< block or function, e.g. "PControl" or "PositionLoop::step"
  const char* field{""};  ///< parameter field, e.g. "kp"; "" when not about a parameter
  int index{-1};          ///< element of an array field; -1 for a scalar field
};

/// Optional error hook: a plain function pointer (no std::function, no heap).
using ErrorHook = void (*)(const ErrorInfo&) noexcept;

namespace detail {
// the user's hook (set_error_hook): one pointer, set at start-up, read on a rejection
inline ErrorHook g_error_hook = nullptr;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables)
}  // namespace detail

/// Install (or, with nullptr, remove) the hook that `report()` calls for errors.
inline void set_error_hook(ErrorHook hook) noexcept { detail::g_error_hook = hook; }

/// Forward an error to the hook (if any) and hand the status back, so that
/// `return report(e);` reads naturally. Warnings and ok never reach the hook.
/// constexpr: a block configured at compile time (constinit, see docs/firmware.md) reports to
/// no hook; a rejected set there is a compile error instead (the initializer is not constant).
constexpr Status report(const ErrorInfo& e) noexcept {
  if (std::is_constant_evaluated()) return e.status;
  if (is_error(e.status) && detail::g_error_hook != nullptr) detail::g_error_hook(e);
  return e.status;
}
constexpr Status report(Status s, const char* where) noexcept { return report(ErrorInfo{s, where, "", -1}); }

namespace detail {
/// A step's report of a value its scalar could not hold: counts it in `count` and reports
/// out_of_range from `where` for `what`. Out of line and not a template (PTP_COLD): the steps
/// that call it save no registers and build no report for the rare case, and with a hot section
/// it is placed there (GCC ignores a section on a template's member).
PTP_COLD inline Status report_saturated(std::uint32_t& count, const char* where, const char* what) noexcept {
  ++count;
  return report(ErrorInfo{Status::out_of_range, where, what, -1});
}
}  // namespace detail

}  // namespace ptp
