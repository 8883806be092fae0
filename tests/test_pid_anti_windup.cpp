// SPDX-License-Identifier: MIT
// PidAntiWindup: tests for float, double and Q15.16.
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
class PidAntiWindupTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(PidAntiWindupTest, Types);

using ptp::test::d;
using ptp::test::t;
template <class T>
double tol(double scale = 1.0) {
  return ptp::test::tol<T>(scale, 8.0);
}

TYPED_TEST(PidAntiWindupTest, PidAntiWindupByHand) {
  using T = TypeParam;
  ptp::PidAntiWindup<T> pid;
  EXPECT_EQ(pid.set_params({.kp = -1, .output_limit = 1, .sample_rate_hz = 1}),
            ptp::Status::invalid_parameter);
  ASSERT_EQ(
      pid.set_params({.kp = 2.0, .ki_per_s = 1.0, .kd = 0.5, .output_limit = 10.0, .sample_rate_hz = 10.0}),
      ptp::Status::ok);
  EXPECT_NEAR(d(pid.step(t<T>(1.0), t<T>(2.0))), 2.0 - 1.0, tol<T>());  // KP e - KD v, integral 0 -> 0.1
  EXPECT_NEAR(d(pid.step(t<T>(1.0), t<T>(0.0))), 2.0 + 0.1, tol<T>());
  for (int k = 0; k < 50; ++k) (void)pid.step(t<T>(20.0), T{});  // saturated: integral held
  const double i = d(pid.integral());
  (void)pid.step(t<T>(20.0), T{});
  EXPECT_NEAR(d(pid.integral()), i, tol<T>());
}

// eq. 6 against its own discretisation and the continuous prototype
}  // namespace
