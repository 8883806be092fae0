// SPDX-License-Identifier: MIT
// LookaheadQueue: against hand-computed values, for float, double and Q15.16.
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
class LookaheadQueueTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(LookaheadQueueTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(LookaheadQueueTest, LookaheadQueueWindowAndHold) {
  using T = TypeParam;
  ptp::LookaheadQueue<T, 3, 2> q;  // x_r(k-2) ... x_r(k+2)
  q.prime(t<T>(5.0));
  for (int j = -2; j <= 2; ++j) EXPECT_EQ(q.at(j), t<T>(5.0));
  for (int i = 1; i <= 4; ++i) q.push(t<T>(10.0 * i));
  // five slots, oldest first: 5, 10, 20, 30, 40 -> x_r(k-2) = 5, x_r(k) = 20, x_r(k+2) = 40
  EXPECT_EQ(q.at(-2), t<T>(5.0));
  EXPECT_EQ(q.current(), t<T>(20.0));
  EXPECT_EQ(q.at(2), t<T>(40.0));
  EXPECT_EQ(q.at(7), t<T>(40.0));        // clamps to the newest
  EXPECT_EQ(q.at(-9), t<T>(5.0));        // and to the oldest
  for (int i = 0; i < 5; ++i) q.hold();  // past the trajectory's end: holds the final value
  for (int j = -2; j <= 2; ++j) EXPECT_EQ(q.at(j), t<T>(40.0));
}

}  // namespace
