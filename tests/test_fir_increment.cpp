// SPDX-License-Identifier: MIT
// FirIncrement: against hand-computed values, for float, double and Q15.16; its equivalence with
// eq. 13 on positions; the same output at any place of the travel.
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class FirIncrementTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(FirIncrementTest, Types);

using ptp::test::d;
using ptp::test::pos;
using ptp::test::tol;

TYPED_TEST(FirIncrementTest, FirIncrementZeroAtRestAndEquivalentToPositionForm) {
  using T = TypeParam;
  const std::array<double, 4> c{0.5, -1.0, 2.0, 0.25};  // N1 = 2, N2 = 2
  ptp::FirIncrement<T, 2, 2> inc;
  ASSERT_EQ(inc.set_params({.c = c}), ptp::Status::ok);
  // eq. 13 with N1 + 1 = 3 past taps: w_i = c_i - c_{i+1} (c_0 = c_5 = 0 at the ends), sum w = 0
  ptp::Fir<T, 3, 2> eq13;
  ASSERT_EQ(eq13.set_params({.w = {-c[0], c[0] - c[1], c[1] - c[2], c[2] - c[3], c[3]}}), ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 2> q;
  q.prime(pos(7.0));
  EXPECT_EQ(inc.step(q), T{});  // zero DC gain by construction
  const double xs[] = {7.0, 9.0, 12.0, 11.0, 20.0, 20.0, 20.0};
  for (double x : xs) {
    (void)q.push(pos(x));
    EXPECT_NEAR(d(inc.step(q)), d(eq13.step(q)), tol<T>(100));
  }
  // hand value for the last window x(k-2..k+2) = 12, 11, 20, 20, 20: increments at k-1..k+2 are
  // -1, 9, 0, 0 -> 0.5 * (-1) + (-1.0) * 9 = -9.5
  EXPECT_NEAR(d(inc.step(q)), -9.5, tol<T>(10));
}

// The step is sum c_j d(k + j) over the queue's increments: against the same sum in double on
// the exact increments, and bit for bit the same at the origin and 1e9 counts away.
TYPED_TEST(FirIncrementTest, TheIncrementsSumAtAnyPlace) {
  using T = TypeParam;
  const ptp::FirIncrementParams<5> p{.c = {0.75, -1.5, 2.25, 0.5, -0.125}};
  const auto run = [&](double base) {
    ptp::FirIncrement<T, 3, 2> f;
    EXPECT_TRUE(ptp::is_ok(f.set_params(p)));
    ptp::LookaheadQueue<T, 4, 2> q;
    const ptp::Position o = pos(base);
    q.prime(o);
    std::vector<double> xs(1, 0.0);
    std::vector<T> out;
    std::uint32_t s = 12345;
    for (int k = 0; k < 200; ++k) {
      s = s * 1664525u + 1013904223u;
      xs.push_back(xs.back() + static_cast<double>(s >> 8) / 65536.0 - 128.0);  // steps of +-128 counts
      (void)q.push(o + ptp::Displacement::from_double(xs.back()));
      out.push_back(f.step(q));
      if (xs.size() >= 6) {  // the window is filled: d(k + j) = x(k + j) - x(k + j - 1), k = n - 3
        const std::size_t n = xs.size() - 1;
        double want = 0.0;
        for (int j = -2; j <= 2; ++j) {
          const std::size_t i = n - 2 + static_cast<std::size_t>(j);
          want += p.c[static_cast<std::size_t>(j + 2)] * (xs[i] - xs[i - 1]);
        }
        EXPECT_NEAR(d(out.back()), want, std::fabs(want) * (sizeof(T) == 4 ? 1e-5 : 1e-9) + tol<T>(10));
      }
    }
    return out;
  };
  const auto here = run(0.0), there = run(1e9), wrapped = run(2147483648.0 - 3000.0);
  EXPECT_EQ(here, there);
  EXPECT_EQ(here, wrapped);
}

}  // namespace
