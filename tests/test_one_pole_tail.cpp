// SPDX-License-Identifier: MIT
// OnePoleTail: against hand-computed values, for float, double and Q15.16.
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
class OnePoleTailTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(OnePoleTailTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(OnePoleTailTest, OnePoleTail) {
  using T = TypeParam;
  ptp::OnePoleTail<T> tail;
  EXPECT_EQ(tail.set_params({.pole = 1.0, .gain = 1.0}), ptp::Status::invalid_parameter);
  ASSERT_EQ(tail.set_params({.pole = 0.5, .gain = 2.0}), ptp::Status::ok);
  EXPECT_NEAR(d(tail.step_increment(t<T>(4.0))), 2.0 * 2.0, tol<T>(4));  // q = 0.5 * 4
  EXPECT_NEAR(d(tail.step_increment(T{})), 2.0 * 1.0, tol<T>(4));        // q = 0.5 * 2
  const T last = tail.step_increment(T{});
  EXPECT_NEAR(d(last), 2.0 * 0.5, tol<T>(4));
  EXPECT_EQ(tail.output(), last);  // the logged share is what the step returned
  // output() is recomputed from the state: a new gain applies to it, the state is kept
  ASSERT_EQ(tail.set_params({.pole = 0.5, .gain = -1.0}), ptp::Status::ok);
  EXPECT_NEAR(d(tail.output()), -0.5, tol<T>(4));
  EXPECT_NEAR(d(tail.state()), 0.5, tol<T>(4));
  tail.reset();
  EXPECT_EQ(tail.state(), T{});
  EXPECT_EQ(tail.output(), T{});
}

}  // namespace
