// SPDX-License-Identifier: MIT
// Byte reader for the libFuzzer harnesses: arbitrary doubles (NaN, Inf, denormals, huge values
// included) and small integers, zero once the input runs out.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <ptp/core/fixed.hpp>
#include <ptp/core/scalar.hpp>

namespace fuzz {

struct Reader {
  const std::uint8_t* d;
  std::size_t n;
  [[nodiscard]] bool empty() const { return n == 0; }
  double f64() {
    double v = 0;
    const std::size_t k = n < sizeof v ? n : sizeof v;
    std::memcpy(&v, d, k);
    d += k;
    n -= k;
    return v;
  }
  std::uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *d++;
  }
  /// A "physical" value: usually moderate, sometimes anything.
  double value() {
    const std::uint8_t m = u8();
    const double v = f64();
    return (m & 3u) == 0 ? v : std::fmod(std::isfinite(v) ? v : 0.0, 1e4);
  }
};

template <class T>
bool nan(T v) {
  return std::isnan(ptp::to_double(v));
}

/// The harness's one property: a block fed finite inputs never yields NaN (Inf may saturate).
inline void check(bool ok) {
  if (!ok) __builtin_trap();
}

/// The first byte picks the scalar type; the harness's run<T>(reader) does the rest.
template <class Run>
int dispatch(const std::uint8_t* data, std::size_t size, Run run) {
  Reader r{data, size};
  switch (r.u8() % 3u) {
    case 0:
      run(r, float{});
      break;
    case 1:
      run(r, double{});
      break;
    default:
      run(r, ptp::fixed<std::int32_t, 16>{});
      break;
  }
  return 0;
}

}  // namespace fuzz
