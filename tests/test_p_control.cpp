// SPDX-License-Identifier: MIT
// PControl: against hand-computed values, for float, double and Q15.16.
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
class PControlTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(PControlTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(PControlTest, PControl) {
  using T = TypeParam;
  ptp::PControl<T> p;
  EXPECT_FALSE(p.ready());
  EXPECT_EQ(p.set_params({.kp = 0.0}), ptp::Status::invalid_parameter);
  EXPECT_EQ(p.set_params({.kp = -1.0}), ptp::Status::invalid_parameter);
  EXPECT_EQ(p.set_params({.kp = std::nan("")}), ptp::Status::not_finite);
  ASSERT_EQ(p.set_params({.kp = 3.2768, .output_limit = 1000.0}), ptp::Status::ok);
  EXPECT_NEAR(d(p.step(t<T>(10.0))), 32.768, tol<T>(33));
  EXPECT_NEAR(d(p.step(t<T>(-500.0))), -1000.0, tol<T>(1000));  // output limit
}

// PLimit::none: v = Kp e with no compare per step (paper 1's P); a limit is refused, not ignored.
TYPED_TEST(PControlTest, WithoutALimit) {
  using T = TypeParam;
  ptp::PControl<T, ptp::PLimit::none> p;
  ASSERT_EQ(p.set_params({.kp = 3.2768}), ptp::Status::ok);
  EXPECT_NEAR(d(p.step(t<T>(-500.0))), -1638.4, tol<T>(1639));  // beyond what a limit of 1000 gives
  EXPECT_EQ(p.set_params({.kp = 1.0, .output_limit = 1000.0}), ptp::Status::invalid_parameter);
  EXPECT_STREQ(p.last_error().field, "output_limit");
  EXPECT_NEAR(d(p.step(t<T>(10.0))), 32.768, tol<T>(33));  // the refused call changed nothing
  EXPECT_NEAR(d(p.output()), 32.768, tol<T>(33));
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    // fixed point saturates in the product: 3.2768 * 20000 is beyond Q15.16, and never wraps
    EXPECT_EQ(p.step(t<T>(20000.0)), T::max());
    EXPECT_EQ(p.step(t<T>(-20000.0)), T::min());
  }
}

}  // namespace
