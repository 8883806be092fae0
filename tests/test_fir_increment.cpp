// FirIncrement: against hand-computed values, for float, double and Q15.16.
#include <ptp/fir.hpp>
#include <ptp/fir_increment.hpp>
#include <ptp/ilc.hpp>
#include <ptp/lookahead_queue.hpp>
#include <ptp/one_pole_tail.hpp>
#include <ptp/p_control.hpp>
#include <ptp/position_loop.hpp>
#include <ptp/sliding_mode.hpp>
#include <ptp/zero_phase_lowpass.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class FirIncrementTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(FirIncrementTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(FirIncrementTest, FirIncrementZeroAtRestAndEquivalentToPositionForm) {
  using T = TypeParam;
  const std::array<double, 4> c{0.5, -1.0, 2.0, 0.25};  // N1 = 2, N2 = 2
  ptp::FirIncrement<T, 2, 2> inc;
  ASSERT_EQ(inc.set_params({.c = c}), ptp::Status::ok);
  // position form with N1 + 1 = 3 past taps: w_i = c_i - c_{i+1} (c_0 = c_5 = 0 at the ends)
  ptp::Fir<T, 3, 2> pos;
  ASSERT_EQ(pos.set_params({.w = {-c[0], c[0] - c[1], c[1] - c[2], c[2] - c[3], c[3]}}), ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 2> q;
  q.prime(t<T>(7.0));
  EXPECT_NEAR(d(inc.step(q)), 0.0, tol<T>());  // zero DC gain by construction
  const double xs[] = {7.0, 9.0, 12.0, 11.0, 20.0, 20.0, 20.0};
  for (double x : xs) {
    q.push(t<T>(x));
    EXPECT_NEAR(d(inc.step(q)), d(pos.step(q)), tol<T>(100));
  }
  // hand value for the last window x(k-2..k+2) = 12, 11, 20, 20, 20: increments at k-1..k+2 are
  // -1, 9, 0, 0 -> 0.5 * (-1) + (-1.0) * 9 = -9.5
  EXPECT_NEAR(d(inc.step(q)), -9.5, tol<T>(10));
}

}  // namespace
