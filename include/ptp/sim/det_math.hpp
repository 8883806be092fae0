// SPDX-License-Identifier: MIT
// ptp/sim/det_math.hpp — a deterministic exp for the plant models.
//
// Built from IEEE basic operations only (+ - * /, each correctly rounded on every conforming
// platform), so the simulated plant gives bit-identical trajectories on the host (glibc) and on
// a Cortex-M target (newlib), whose libm transcendentals differ in the last ulp. Accuracy: a
// few ulp over the range the plants use (|x| < 700). Build with -ffp-contract=off (ptp's
// presets do): a fused multiply-add would round differently.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

namespace ptp::sim {

/// e^x: halve x until |x| < 2^-8, a degree-10 Taylor series, then square back.
[[nodiscard]] constexpr double det_exp(double x) noexcept {
  if (!(x == x)) return x;
  if (x > 709.0) return 1.7976931348623157e308;  // saturate at the largest finite double
  if (x < -745.0) return 0.0;
  int k = 0;
  double r = x;
  while (r > 0.00390625 || r < -0.00390625) {
    r *= 0.5;
    ++k;
  }
  double term = 1.0, sum = 1.0;
  for (int i = 1; i <= 10; ++i) {
    term = term * r / static_cast<double>(i);
    sum += term;
  }
  for (int i = 0; i < k; ++i) sum *= sum;
  return sum;
}

}  // namespace ptp::sim
