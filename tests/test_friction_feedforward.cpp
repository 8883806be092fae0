// SPDX-License-Identifier: MIT
// FrictionFeedforward: hand values, the drive integrator's share in steady motion, the bound
// that keeps fixed point from wrapping, refused parameters; float, double and Q15.16.
#include <ptp/core/fixed.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/friction_feedforward.hpp>
#include <ptp/paper1/p_control.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class FrictionFeedforwardTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(FrictionFeedforwardTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

constexpr ptp::FrictionFeedforwardParams kHand{.pole = 0.5, .gain = 2.0, .rate_band = 4.0};

TYPED_TEST(FrictionFeedforwardTest, HandValues) {
  using T = TypeParam;
  auto b = ptp::test::configured<ptp::FrictionFeedforward<T>>(kHand);
  // dx -> s = sat(dx / 4), l = 0.5 l + 0.5 s, v = 2 (s - l)
  const std::array<std::array<double, 3>, 4> steps{{{2.0, 0.5, 0.25},   // inside the band
                                                    {8.0, 1.0, 0.625},  // beyond it: the full sign
                                                    {0.0, 0.0, 0.3125},
                                                    {-100.0, -1.0, -0.34375}}};
  for (const auto& [dx, s, l] : steps) {
    const T v = b.step_increment(t<T>(dx));
    EXPECT_NEAR(d(v), 2.0 * (s - l), tol<T>(4)) << "dx = " << dx;
    EXPECT_NEAR(d(b.sign()), s, tol<T>(4));
    EXPECT_NEAR(d(b.state()), l, tol<T>(4));
    EXPECT_EQ(b.output(), v);  // the logged share is what the step returned
  }
  // a new gain applies to the kept state; reset clears it
  ASSERT_EQ(b.set_params({.pole = 0.5, .gain = -1.0, .rate_band = 4.0}), ptp::Status::ok);
  EXPECT_NEAR(d(b.output()), -1.0 * (-1.0 + 0.34375), tol<T>(4));
  b.reset();
  EXPECT_EQ(b.output(), T{});
  EXPECT_EQ(b.state(), T{});
}

TYPED_TEST(FrictionFeedforwardTest, SteadyMotionIsLeftToTheDrivesIntegrator) {
  using T = TypeParam;
  // with the drive's integrator (a < 1) the term is a kick that decays: in steady motion the
  // integrator carries the friction; without one (a = 1) it is the plain sign
  auto pi_drive =
      ptp::test::configured<ptp::FrictionFeedforward<T>>({.pole = 0.9, .gain = 3.0, .rate_band = 1.0});
  auto p_drive =
      ptp::test::configured<ptp::FrictionFeedforward<T>>({.pole = 1.0, .gain = 3.0, .rate_band = 1.0});
  const T first = pi_drive.step_increment(t<T>(5.0));
  EXPECT_NEAR(d(first), 3.0 * 0.9, tol<T>(4));  // s = 1, l = 0.1
  T v{};
  for (int k = 0; k < 200; ++k) {
    v = pi_drive.step_increment(t<T>(5.0));
    EXPECT_NEAR(d(p_drive.step_increment(t<T>(5.0))), 3.0, tol<T>(4));
  }
  EXPECT_NEAR(d(v), 0.0, tol<T>(4, 16));
  // the move ends: the kick the other way takes back what the integrator carries
  EXPECT_NEAR(d(pi_drive.step_increment(T{})), -3.0 * 0.9, tol<T>(4, 16));
  EXPECT_NEAR(d(p_drive.step_increment(T{})), 0.0, tol<T>(4));
}

TYPED_TEST(FrictionFeedforwardTest, TheOutputStaysWithinTwiceTheGain) {
  using T = TypeParam;
  // the worst input for a high-pass: a long motion one way (l near 1), then the other way
  // (s = -1), then flips every sample, with a slow pole; |s| <= 1 and |l| <= 1 bound |v| by
  // 2 |c|, in fixed point too (every operation saturates)
  auto b =
      ptp::test::configured<ptp::FrictionFeedforward<T>>({.pole = 0.999, .gain = 1000.0, .rate_band = 0.5});
  double worst = 0.0;
  for (int k = 0; k < 12000; ++k) {
    const double dx = k < 8000 ? 1e4 : (k < 8001 || k % 2 == 0 ? -1e4 : 1e4);
    worst = std::max(worst, std::fabs(d(b.step_increment(t<T>(dx)))));
    ASSERT_LE(std::fabs(d(b.state())), 1.0 + tol<T>(1));
  }
  EXPECT_LE(worst, 2000.0 + tol<T>(2000));
  EXPECT_GT(worst, 1990.0);  // the reversal does reach it
  // non-finite or huge increments do not poison the state (float and double)
  if constexpr (!ptp::scalar_traits<T>::is_fixed) {
    (void)b.step_increment(std::numeric_limits<T>::quiet_NaN());
    EXPECT_TRUE(std::isfinite(d(b.state())));
    (void)b.step_increment(std::numeric_limits<T>::infinity());
    EXPECT_NEAR(d(b.sign()), 1.0, 0.0);
    EXPECT_TRUE(std::isfinite(d(b.output())));
  }
}

TYPED_TEST(FrictionFeedforwardTest, StepTakesTheIncrementAtTheLead) {
  using T = TypeParam;
  using Q = ptp::LookaheadQueue<T, 2, 2>;  // x_r(k - 1) ... x_r(k + 2)
  Q q;
  q.prime(ptp::test::pos(0.0));
  for (double x : {0.0, 1.0, 3.0, 6.0})
    (void)q.push(ptp::test::pos(x));  // x_r(k-1) 0, x_r(k) 1, x_r(k+1) 3, x_r(k+2) 6
  auto lead1 = ptp::test::configured<ptp::FrictionFeedforward<T, 1>>(kHand);
  auto lead2 = ptp::test::configured<ptp::FrictionFeedforward<T, 2>>(kHand);
  T u{};
  EXPECT_EQ(ptp::test::count_allocations([&] { u = lead1.step(q); }), 0u);
  EXPECT_NEAR(d(u), 2.0 * (0.5 - 0.25), tol<T>(4));                // dx = 3 - 1 = 2: s = 0.5
  EXPECT_NEAR(d(lead2.step(q)), 2.0 * (0.75 - 0.375), tol<T>(4));  // dx = 6 - 3 = 3: s = 0.75

  // in a loop: its share of the sum
  ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::FrictionFeedforward<T, 1>> loop;
  ptp::test::configure(loop.template block<0>(), {.kp = 1.0});  // e = x_r(k) - x = 0
  ptp::test::configure(loop.template block<1>(), kHand);
  EXPECT_NEAR(d(loop.step(q, ptp::test::pos(1.0))), 0.5, tol<T>(4));
}

TYPED_TEST(FrictionFeedforwardTest, RefusedParametersChangeNothing) {
  using T = TypeParam;
  auto b = ptp::test::configured<ptp::FrictionFeedforward<T>>(kHand);
  (void)b.step_increment(t<T>(2.0));
  const T kept = b.output();
  auto p = kHand;
  p.pole = 1.5;
  EXPECT_EQ(b.set_params(p), ptp::Status::invalid_parameter);
  EXPECT_STREQ(b.last_error().field, "pole");
  p = kHand;
  p.rate_band = 0.0;
  EXPECT_EQ(b.set_params(p), ptp::Status::invalid_parameter);
  EXPECT_STREQ(b.last_error().field, "rate_band");
  p = kHand;
  p.gain = std::nan("");
  EXPECT_EQ(b.set_params(p), ptp::Status::not_finite);
  EXPECT_STREQ(b.last_error().field, "gain");
  EXPECT_EQ(b.output(), kept);
  // the accepted coefficients stay: the next step is the hand value's
  EXPECT_NEAR(d(b.step_increment(t<T>(8.0))), 2.0 * (1.0 - 0.625), tol<T>(4));
}

TEST(FrictionFeedforward, Q15RefusesABandItCannotHold) {
  ptp::FrictionFeedforward<ptp::q15> b;
  EXPECT_EQ(b.set_params({.pole = 0.5, .gain = 0.25, .rate_band = 0.5}), ptp::Status::out_of_range);
  EXPECT_STREQ(b.last_error().field, "rate_band");  // 1 / 0.5 = 2: beyond Q15
  EXPECT_FALSE(b.ready());
  ASSERT_EQ(b.set_params({.pole = 0.5, .gain = 0.25, .rate_band = 4.0}), ptp::Status::ok);
  EXPECT_NEAR(ptp::to_double(b.step_increment(ptp::q15(0.5))), 0.25 * (0.125 - 0.0625), 1e-3);
}

}  // namespace
