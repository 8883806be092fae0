// SPDX-License-Identifier: MIT
// PiFreeze: tests for float, double and Q15.16.
#include <ptp/design/nctf_design.hpp>
#include <ptp/paper2/conditional_notch.hpp>
#include <ptp/paper2/nct_table.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pi_freeze.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
template <class T>
class PiFreezeTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(PiFreezeTest, Types);

using ptp::test::d;
using ptp::test::t;
template <class T>
double tol(double scale = 1.0) {
  return ptp::test::tol<T>(scale, 8.0);
}

TYPED_TEST(PiFreezeTest, PiFreezeRuleOfEq1) {
  using T = TypeParam;
  ptp::PiFreeze<T> pi;
  EXPECT_EQ(pi.set_params({.kp = 1.0, .ki_per_s = 1.0, .output_limit = 0.0, .sample_rate_hz = 1.0}),
            ptp::Status::invalid_parameter);  // no limit
  EXPECT_EQ(pi.set_params({.kp = 0.0, .ki_per_s = 0.0, .output_limit = 1.0, .sample_rate_hz = 1.0}),
            ptp::Status::invalid_parameter);  // no gain
  ASSERT_EQ(pi.set_params({.kp = 1.0, .ki_per_s = 0.5, .output_limit = 2.0, .sample_rate_hz = 10.0}),
            ptp::Status::ok);
  // unsaturated: integrates x dt (KI / f_s = 0.05 per sample)
  EXPECT_NEAR(d(pi.step(t<T>(1.0))), 1.0, tol<T>());  // u0 = 1, ui = 0 (before this sample's integration)
  EXPECT_NEAR(d(pi.integral_output()), 0.05, tol<T>());
  EXPECT_FALSE(pi.frozen());
  // saturated with x ui >= 0: frozen (eq. 1)
  for (int k = 0; k < 5; ++k) (void)pi.step(t<T>(10.0));
  EXPECT_TRUE(pi.frozen());
  const double held = d(pi.integral_output());
  EXPECT_NEAR(d(pi.step(t<T>(10.0))), 2.0, tol<T>());    // output at the limit
  EXPECT_NEAR(d(pi.integral_output()), held, tol<T>());  // not wound up
  // saturated but x ui < 0: integrates (unwinds)
  (void)pi.step(t<T>(-10.0));
  EXPECT_FALSE(pi.frozen());
  EXPECT_NEAR(d(pi.integral_output()), held - 0.5, tol<T>(10));
  pi.reset();
  EXPECT_EQ(pi.integral(), T{});
}

}  // namespace
