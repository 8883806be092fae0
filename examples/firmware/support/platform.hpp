// SPDX-License-Identifier: MIT
// Output and exit for the firmware examples: ARM semihosting on the target (QEMU), stdio on
// the host build of the same example. Formatting is done here with integers only: no printf,
// so no heap and the same text on both sides.
#pragma once

#include <ptp/core/fixed.hpp>
#include <ptp/core/scalar.hpp>
#include <ptp/core/status.hpp>

#include <cstdint>

namespace fw {

/// The loop's scalar: float on cores with an FPU (PTP_FW_FLOAT, set for M4F/M7), Q15.16 without.
#if defined(PTP_FW_FLOAT)
using Scalar = float;
#else
using Scalar = ptp::fixed<std::int32_t, 16>;
#endif

void write(const char* s) noexcept;  // one string
[[noreturn]] void exit(int code) noexcept;

/// Print "name value\n" with value a signed integer.
inline void metric(const char* name, std::int64_t v) noexcept {
  char buf[24];
  int n = 0;
  const bool neg = v < 0;
  std::uint64_t u = neg ? static_cast<std::uint64_t>(-(v + 1)) + 1u : static_cast<std::uint64_t>(v);
  do {
    buf[n++] = static_cast<char>('0' + static_cast<int>(u % 10u));
    u /= 10u;
  } while (u != 0 && n < 22);
  if (neg) buf[n++] = '-';
  char out[24];
  for (int i = 0; i < n; ++i) out[i] = buf[n - 1 - i];
  out[n] = '\0';
  write(name);
  write(" ");
  write(out);
  write("\n");
}
/// A length in metres printed as whole nanometres (rounded).
inline void metric_nm(const char* name, double metres) noexcept {
  const double nm = metres * 1e9;
  metric(name, static_cast<std::int64_t>(nm < 0 ? nm - 0.5 : nm + 0.5));
}

/// v rounded to the nearest integer (half away from zero), in integers or on the FPU: a command
/// as a DAC code or in uA, in an interrupt without double arithmetic.
template <class T>
std::int32_t rounded(T v) noexcept {
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    constexpr int F = T::frac_bits;
    const std::int32_t r = v.raw();
    const std::int32_t half = std::int32_t{1} << (F - 1);
    return r >= 0 ? (r + half) >> F : -((-r + half) >> F);
  } else {
    return static_cast<std::int32_t>(v < T{} ? v - static_cast<T>(0.5) : v + static_cast<T>(0.5));
  }
}

/// A firmware's own constant parameters were rejected: print which and stop with exit code 2.
inline void require(ptp::Status s, const char* what) noexcept {
  if (!ptp::is_error(s)) return;
  write("error: ");
  write(what);
  write(": ");
  write(ptp::to_string(s));
  write("\n");
  exit(2);
}

}  // namespace fw
