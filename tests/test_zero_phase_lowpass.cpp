// SPDX-License-Identifier: MIT
// ZeroPhaseLowpass: against hand-computed values, for float, double and Q15.16.
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper1/zero_phase_lowpass.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class ZeroPhaseLowpassTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(ZeroPhaseLowpassTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(ZeroPhaseLowpassTest, ZeroPhaseLowpassIsSymmetricWithUnitDcGain) {
  using T = TypeParam;
  ptp::ZeroPhaseLowpass<T, 1> f;
  EXPECT_EQ(f.set_params({.cutoff_hz = 600.0, .sample_rate_hz = 1000.0}),
            ptp::Status::inconsistent);  // above Nyquist
  ASSERT_EQ(f.set_params({.cutoff_hz = 100.0, .sample_rate_hz = 1000.0}), ptp::Status::ok);
  std::array<T, 101> x{};
  x[50] = t<T>(100.0);
  f.apply(x);
  for (std::size_t i = 0; i < 50; ++i)
    EXPECT_NEAR(d(x[50 - i]), d(x[50 + i]), tol<T>(100) * 4) << i;  // zero phase
  double sum = 0;
  for (auto v : x) sum += d(v);
  EXPECT_NEAR(sum, 100.0, 0.01 * 100.0);  // unit DC gain
  // a constant record passes unchanged (steady-state start), an alternating one is removed
  std::array<T, 64> c{}, alt{};
  for (std::size_t i = 0; i < 64; ++i) {
    c[i] = t<T>(3.0);
    alt[i] = t<T>(i % 2 ? 10.0 : -10.0);
  }
  f.apply(c);
  f.apply(alt);
  for (std::size_t i = 0; i < 64; ++i) EXPECT_NEAR(d(c[i]), 3.0, tol<T>(3) * 4);
  for (std::size_t i = 16; i < 48; ++i) EXPECT_LT(std::fabs(d(alt[i])), 0.05);
}

}  // namespace
