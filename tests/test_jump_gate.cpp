// SPDX-License-Identifier: MIT
// JumpGate: a step's one-sample rate is dropped, continuous motion passes, bad input and bad
// parameters get a status; for float, double and Q15.16.
#include <ptp/paper2/jump_gate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class JumpGateTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(JumpGateTest, Types);

using ptp::test::d;
using ptp::test::t;

TYPED_TEST(JumpGateTest, DropsTheImpulseOfAStepAndPassesContinuousMotion) {
  using T = TypeParam;
  ptp::JumpGate<T> g;
  ASSERT_EQ(g.set_params({}), ptp::Status::ok);
  // a step: the backward difference is one sample of Delta / T, then rest again
  for (double r : {0.0, 0.0, 500.0, 0.0, 0.0}) {
    EXPECT_EQ(d(g.step(t<T>(r))), 0.0);
    EXPECT_EQ(g.dropped(), r != 0.0);
  }
  // a ramp from rest: only its first sample is dropped; a sign change in motion passes
  const std::vector<double> ramp{2.0, 2.0, 2.0, -2.0, -2.0, 0.0, 3.0, 3.0};
  const std::vector<double> want{0.0, 2.0, 2.0, -2.0, -2.0, 0.0, 0.0, 3.0};
  for (std::size_t k = 0; k < ramp.size(); ++k) EXPECT_EQ(d(g.step(t<T>(ramp[k]))), want[k]) << k;
  // reset: at rest again, so the next rate is a start from rest
  (void)g.step(t<T>(1.0));
  g.reset();
  EXPECT_EQ(d(g.step(t<T>(1.0))), 0.0);
}

TYPED_TEST(JumpGateTest, ARestBandPassesSmallRatesAndStillDropsTheJump) {
  using T = TypeParam;
  ptp::JumpGate<T> g;
  ASSERT_EQ(g.set_params({.rest_rate = 0.25}), ptp::Status::ok);
  EXPECT_EQ(d(g.step(t<T>(0.125))), 0.125);  // within the band: rest, passed on
  EXPECT_EQ(d(g.step(t<T>(-0.25))), -0.25);
  EXPECT_EQ(d(g.step(t<T>(4.0))), 0.0);  // leaves rest: dropped
  EXPECT_EQ(d(g.step(t<T>(4.0))), 4.0);
}

TEST(JumpGate, RejectsBadParametersAndKeepsBadInputBounded) {
  ptp::JumpGate<double> g;
  EXPECT_FALSE(g.ready());
  EXPECT_EQ(g.set_params({.rest_rate = -1.0}), ptp::Status::invalid_parameter);
  EXPECT_EQ(g.set_params({.rest_rate = std::nan("")}), ptp::Status::not_finite);
  EXPECT_FALSE(g.ready());
  ASSERT_EQ(g.set_params({.rest_rate = 0.0}), ptp::Status::ok);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(g.step(std::nan("")), 0.0);  // not a number: no rate, still at rest
  EXPECT_EQ(g.step(inf), 0.0);           // leaves rest: dropped
  const double next = g.step(inf);       // in motion: passed on, clamped
  EXPECT_TRUE(std::isfinite(next));
  EXPECT_EQ(next, ptp::safe_limit<double>());
  EXPECT_EQ(g.step(0.0), 0.0);
  EXPECT_EQ(g.step(1.0), 0.0);  // the state was not poisoned: a start from rest is still seen
  // Q15: a rest band the format cannot hold is rejected when set
  ptp::JumpGate<ptp::q15> q;
  EXPECT_EQ(q.set_params({.rest_rate = 10.0}), ptp::Status::out_of_range);
}

}  // namespace
