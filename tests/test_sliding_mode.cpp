// SPDX-License-Identifier: MIT
// SlidingMode: against hand-computed values, for float, double and Q15.16.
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
class SlidingModeTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(SlidingModeTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(SlidingModeTest, SlidingModeLayerAndSaturation) {
  using T = TypeParam;
  ptp::SlidingMode<T> smc;
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 0.0, .delta = 8.0, .f_max = 100.0}),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 0.0, .f_max = 100.0}),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = -1.0}),
            ptp::Status::invalid_parameter);
  ASSERT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 100.0}), ptp::Status::ok);
  // the block takes the error e = x_r - x (the loop forms it in integers)
  // first sample: de = 0, p = lambda e = 2 -> 100 * 2/8 = 25
  EXPECT_NEAR(d(smc.step(t<T>(2.0))), 25.0, tol<T>(25));
  // next: e = 4 (reference +3, measurement +1) -> de = 2, p = 6 -> 75
  EXPECT_NEAR(d(smc.step(t<T>(4.0))), 75.0, tol<T>(75));
  EXPECT_NEAR(d(smc.surface()), 6.0, tol<T>(6));
  // saturation
  EXPECT_NEAR(d(smc.step(t<T>(91.0))), 100.0, tol<T>(100));
  EXPECT_NEAR(d(smc.step(t<T>(-109.0))), -100.0, tol<T>(100));
  // output() is recomputed from the stored surface: the same bits as the step returned, in the
  // layer, saturated either way and for NaN (-f_max, as sat() clamps it to -1)
  for (const double x : {9.5, 12.0, 200.0, -200.0, std::nan("")}) {
    const T u = smc.step(t<T>(x - 9.0));
    EXPECT_EQ(smc.output(), u) << x;
  }
  if constexpr (!ptp::scalar_traits<T>::is_fixed) {  // (fixed point reads NaN as 0)
    EXPECT_EQ(smc.output(), -t<T>(100.0));
  }
  // a moving reference tracked exactly gives e = 0 and de = 0: no output (x_r differenced like x)
  smc.reset();
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(d(smc.step(T{})), 0.0, tol<T>());
}

// Inside the layer the term is s f_max / delta, one product with a slope set_params computes;
// at |s| = delta it is saturated. A slope the scalar type cannot hold is refused (naming delta).
TYPED_TEST(SlidingModeTest, TheLayerEdgeAndTheSlope) {
  using T = TypeParam;
  ptp::SlidingMode<T> smc;
  ASSERT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 100.0}), ptp::Status::ok);
  // first sample: de = 0, s = e = 7.5 -> 100 * 7.5 / 8
  EXPECT_NEAR(d(smc.step(t<T>(7.5))), 93.75, tol<T>(94));
  smc.reset();
  EXPECT_EQ(smc.step(t<T>(8.0)), t<T>(100.0));  // s = delta: saturated, exactly f_max
  smc.reset();
  EXPECT_EQ(smc.step(t<T>(-8.0)), t<T>(-100.0));
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    // f_max and delta fit Q15.16, f_max / delta = 60000 does not: refused, and the block keeps
    // its parameters
    EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 0.5, .f_max = 30000.0}),
              ptp::Status::out_of_range);
    EXPECT_STREQ(smc.last_error().field, "delta");
    smc.reset();
    EXPECT_NEAR(d(smc.step(t<T>(4.0))), 50.0, tol<T>(50));
  }
}

}  // namespace
