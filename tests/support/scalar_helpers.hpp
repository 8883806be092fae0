// SPDX-License-Identifier: MIT
// Helpers for tests written once for float, double and the fixed-point types.
#pragma once

#include <ptp/axis/position.hpp>
#include <ptp/core/scalar.hpp>
#include <ptp/core/status.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace ptp::test {

template <class T>
double d(T v) {
  return ptp::to_double(v);
}
template <class T>
T t(double v) {
  return ptp::from_double<T>(v);
}
/// An absolute position of `counts` (with a fraction), modulo 2^32 counts.
inline ptp::Position pos(double counts) { return ptp::Position::from_double(counts); }

/// Tolerance for a value of magnitude ~scale: `lsb` least-significant bits of a fixed-point
/// format (its resolution scaled by the magnitude), or float rounding otherwise.
template <class T>
double tol(double scale = 1.0, double lsb = 4.0) {
  if constexpr (ptp::scalar_traits<T>::is_fixed)
    return lsb * ptp::to_double(T::epsilon()) * std::max(1.0, scale);
  else
    return 1e-5 * std::max(1.0, scale);
}

/// A block configured from designated parameters; a rejected set fails the test, naming the field.
template <class B>
B configured(const typename B::Params& p) {
  B b;
  const ptp::Status s = b.set_params(p);
  EXPECT_TRUE(ptp::is_usable(s)) << ptp::to_string(s) << " " << b.last_error().where << "."
                                 << b.last_error().field;
  return b;
}

/// Configure a block in place; a rejected set fails the test, naming the field.
template <class B>
void configure(B& b, const typename B::Params& p) {
  const ptp::Status s = b.set_params(p);
  EXPECT_TRUE(ptp::is_usable(s)) << ptp::to_string(s) << " " << b.last_error().where << "."
                                 << b.last_error().field;
}

}  // namespace ptp::test
