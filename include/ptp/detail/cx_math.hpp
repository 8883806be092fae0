// SPDX-License-Identifier: MIT
// ptp/cx_math.hpp — the few <cmath> functions the parameter checks and designs use, usable in
// constant expressions: a block can then be configured at compile time (constinit, see
// docs/firmware.md), so that the image carries only its scalar-typed coefficients and none of
// the double design code.
//
// At run time each function is exactly the <cmath> one (std::is_constant_evaluated() picks it),
// so nothing changes for blocks configured at run time. At compile time: isfinite and fabs are
// exact; sin, cos and tan are Taylor series after reduction to [-pi/4, pi/4] (within a few ulp of
// libm for the arguments the designs use), exp is 2^k e^r with |r| <= ln2/2.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <limits>
#include <type_traits>

namespace ptp::cx {

constexpr bool isfinite(double x) noexcept {
  if (std::is_constant_evaluated())
    return x == x && x != std::numeric_limits<double>::infinity() &&
           x != -std::numeric_limits<double>::infinity();
  return std::isfinite(x);
}
constexpr double fabs(double x) noexcept {
  if (std::is_constant_evaluated()) return x < 0.0 ? -x : x;
  return std::fabs(x);
}

namespace detail {
inline constexpr double pi = 3.141592653589793238462643383279502884;
// sin and cos of r in [-pi/4, pi/4]: the Taylor terms fall below 1e-17 by the 12th
constexpr double sin_small(double r) noexcept {
  double term = r, sum = r;
  for (int k = 1; k < 12; ++k) {
    term *= -r * r / static_cast<double>((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}
constexpr double cos_small(double r) noexcept {
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 12; ++k) {
    term *= -r * r / static_cast<double>((2 * k - 1) * (2 * k));
    sum += term;
  }
  return sum;
}
// x = q pi/2 + r with |r| <= pi/4 (q mod 4 returned); for the moderate arguments of a design
constexpr double reduce(double x, int& quadrant) noexcept {
  const double q = x / (pi / 2.0);
  // nearest, ties away from zero: the sign picks -0.5 or +0.5 before the truncating cast
  // NOLINTBEGIN(bugprone-incorrect-roundings)
  const double n = q < 0.0 ? static_cast<double>(static_cast<long long>(q - 0.5))
                           : static_cast<double>(static_cast<long long>(q + 0.5));
  // NOLINTEND(bugprone-incorrect-roundings)
  quadrant = static_cast<int>(static_cast<long long>(n) & 3);
  return x - n * (pi / 2.0);
}
}  // namespace detail

constexpr double sin(double x) noexcept {
  if (!std::is_constant_evaluated()) return std::sin(x);
  int q = 0;
  const double r = detail::reduce(x, q);
  switch (q) {
    case 0:
      return detail::sin_small(r);
    case 1:
      return detail::cos_small(r);
    case 2:
      return -detail::sin_small(r);
    default:
      return -detail::cos_small(r);
  }
}
constexpr double cos(double x) noexcept {
  if (!std::is_constant_evaluated()) return std::cos(x);
  int q = 0;
  const double r = detail::reduce(x, q);
  switch (q) {
    case 0:
      return detail::cos_small(r);
    case 1:
      return -detail::sin_small(r);
    case 2:
      return -detail::cos_small(r);
    default:
      return detail::sin_small(r);
  }
}
constexpr double tan(double x) noexcept {
  if (!std::is_constant_evaluated()) return std::tan(x);
  return sin(x) / cos(x);
}
constexpr double exp(double x) noexcept {
  if (!std::is_constant_evaluated()) return std::exp(x);
  if (!(x == x)) return x;
  if (x > 709.0) return std::numeric_limits<double>::infinity();
  if (x < -745.0) return 0.0;
  constexpr double ln2 = 0.693147180559945309417232121458176568;
  const double kq = x / ln2;
  // nearest, ties away from zero, by the sign (as reduce())
  // NOLINTBEGIN(bugprone-incorrect-roundings)
  const long long k = kq < 0.0 ? static_cast<long long>(kq - 0.5) : static_cast<long long>(kq + 0.5);
  // NOLINTEND(bugprone-incorrect-roundings)
  const double r = x - static_cast<double>(k) * ln2;
  double term = 1.0, sum = 1.0;
  for (int i = 1; i < 20; ++i) {
    term *= r / static_cast<double>(i);
    sum += term;
  }
  for (long long i = 0; i < k; ++i) sum *= 2.0;
  for (long long i = 0; i > k; --i) sum *= 0.5;
  return sum;
}

}  // namespace ptp::cx
