// SPDX-License-Identifier: MIT
// RippleFeedforward and design::RippleFit: hand values, the period's wrap on both sides of the
// origin, the phase in integer counts (the same table point 1e9 counts away and across the wrap),
// refused parameters, and a fit that recovers a known ripple; float, double and Q15.16.
#include <ptp/core/fixed.hpp>
#include <ptp/design/ripple_fit.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/ripple_feedforward.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class RippleFeedforwardTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(RippleFeedforwardTest, Types);

using ptp::test::d;
using ptp::test::pos;
using ptp::test::t;
using ptp::test::tol;

// four points over a pitch of 8: point i at 2 i
ptp::RippleFeedforwardParams<4> hand_params() {
  ptp::RippleFeedforwardParams<4> p;
  p.pitch_counts = 8.0;
  p.origin_counts = 0.0;
  p.accel_gain = {1.0, 2.0, 3.0, 4.0};
  p.rate_gain = {0.5, 0.5, 0.5, -0.5};
  return p;
}

TYPED_TEST(RippleFeedforwardTest, TheTableIsPeriodicOnBothSidesOfTheOrigin) {
  using T = TypeParam;
  const auto b = ptp::test::configured<ptp::RippleFeedforward<T, 4>>(hand_params());
  // x -> the table at x / 2 points, modulo 4, interpolated (the last interval towards point 0)
  const std::array<std::array<double, 2>, 9> cases{{{0.0, 1.0},
                                                    {2.0, 2.0},
                                                    {3.0, 2.5},
                                                    {7.0, 2.5},  // between point 3 (4) and point 0 (1)
                                                    {8.0, 1.0},
                                                    {17.0, 1.5},
                                                    {-1.0, 2.5},  // the floor of -0.5 is -1: point 3
                                                    {-8.0, 1.0},
                                                    {-13.0, 2.5}}};
  for (const auto& [x, g] : cases) {
    EXPECT_NEAR(d(b.accel_gain_at(pos(x))), g, tol<T>(4)) << "x = " << x;
    // 8e8 counts (10^8 pitches) away and across the 2^32 wrap: the same point
    EXPECT_EQ(b.accel_gain_at(pos(x + 8e8)), b.accel_gain_at(pos(x))) << "x = " << x;
    EXPECT_EQ(b.accel_gain_at(pos(x + 4294967296.0 * 8.0)), b.accel_gain_at(pos(x))) << "x = " << x;
  }
  EXPECT_NEAR(d(b.rate_gain_at(pos(6.0))), -0.5, tol<T>(1));
  EXPECT_NEAR(d(b.rate_gain_at(pos(7.0))), 0.0, tol<T>(1));  // halfway from -0.5 back to 0.5
}

// The step keeps the phase in integers: along a move it equals the phase taken afresh from the
// position, also when the move crosses the 2^31 wrap of the count.
TYPED_TEST(RippleFeedforwardTest, ThePhaseFollowsTheReferenceExactly) {
  using T = TypeParam;
  auto p = hand_params();
  p.pitch_counts = 1000.5;
  p.origin_counts = 123.25;
  const auto run = [&](double base) {
    auto b = ptp::test::configured<ptp::RippleFeedforward<T, 4, 1>>(p);
    ptp::LookaheadQueue<T, 2, 2> q;
    const ptp::Position o = pos(base);
    q.prime(o);
    std::vector<T> out;
    for (int k = 0; k < 400; ++k) {
      const double x = 0.5 * 37.3 * k * (k < 200 ? k : 400 - k) / 200.0;
      (void)q.push(o + ptp::Displacement::from_double(x));
      out.push_back(b.step(q));
    }
    return out;
  };
  EXPECT_EQ(run(0.0), run(1000.5 * 1e6));  // a whole number of pitches away: the same phase
  EXPECT_EQ(run(2147483648.0 - 2000.0), run(2147483648.0 - 2000.0 + 1000.5 * 2.0));
}

TYPED_TEST(RippleFeedforwardTest, StepTakesTheDifferencesAtTheLead) {
  using T = TypeParam;
  auto b = ptp::test::configured<ptp::RippleFeedforward<T, 4, 1>>(hand_params());
  using Q = ptp::LookaheadQueue<T, 2, 2>;  // x_r(k - 1) ... x_r(k + 2)
  Q q;
  q.prime(pos(0.0));
  for (double x : {0.0, 1.0, 3.0, 6.0}) (void)q.push(pos(x));  // x_r(k-1) 0, x_r(k) 1, x_r(k+1) 3, x_r(k+2) 6
  // Lead 1: x = x_r(k+1) = 3, d1 = 3 - 1 = 2, d2 = 6 - 2 * 3 + 1 = 1; g_a(3) = 2.5, g_v(3) = 0.5
  T u{};
  EXPECT_EQ(ptp::test::count_allocations([&] { u = b.step(q); }), 0u);
  EXPECT_NEAR(d(u), 2.5 * 1.0 + 0.5 * 2.0, tol<T>(4));
  EXPECT_EQ(b.output(), u);
  b.reset();
  EXPECT_EQ(b.output(), T{});

  // in a loop: its share of the sum
  ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::RippleFeedforward<T, 4, 1>> loop;
  ptp::test::configure(loop.template block<0>(), {.kp = 1.0});  // e = x_r(k) - x = 0
  ptp::test::configure(loop.template block<1>(), hand_params());
  EXPECT_NEAR(d(loop.step(q, pos(1.0))), 3.5, tol<T>(4));
}

TYPED_TEST(RippleFeedforwardTest, RefusedParametersChangeNothing) {
  using T = TypeParam;
  auto b = ptp::test::configured<ptp::RippleFeedforward<T, 4>>(hand_params());
  auto p = hand_params();
  p.pitch_counts = 0.5;
  EXPECT_EQ(b.set_params(p), ptp::Status::invalid_parameter);
  EXPECT_STREQ(b.last_error().field, "pitch_counts");
  p = hand_params();
  p.accel_gain[2] = std::nan("");
  EXPECT_TRUE(ptp::is_error(b.set_params(p)));
  EXPECT_STREQ(b.last_error().field, "accel_gain");
  EXPECT_EQ(b.last_error().index, 2);
  p = hand_params();
  p.origin_counts = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(ptp::is_error(b.set_params(p)));
  EXPECT_NEAR(d(b.accel_gain_at(pos(3.0))), 2.5, tol<T>(4));  // the accepted tables stay
}

// The phase is formed in integers, not in T: a Q15 block (range +-1) takes any pitch.
TEST(RippleFeedforward, Q15TakesThePhaseInIntegers) {
  ptp::RippleFeedforward<ptp::q15, 4> b;
  auto p = hand_params();
  p.accel_gain = {0.1, 0.2, 0.3, 0.4};
  p.rate_gain = {};
  p.pitch_counts = 8.0;  // 4 points over 8 counts
  EXPECT_EQ(b.set_params(p), ptp::Status::ok);
  EXPECT_NEAR(ptp::to_double(b.accel_gain_at(pos(1.0))), 0.1 + 0.5 * 0.1, 1e-3);
  p.pitch_counts = 4.0;  // one count per point: finer than the phase's integer arithmetic takes
  EXPECT_EQ(b.set_params(p), ptp::Status::out_of_range);
  EXPECT_STREQ(b.last_error().field, "pitch_counts");
  p.pitch_counts = 3e9;  // beyond a Displacement's 2^31 counts
  EXPECT_EQ(b.set_params(p), ptp::Status::invalid_parameter);
  EXPECT_STREQ(b.last_error().field, "pitch_counts");
}

TEST(RippleFit, RecoversAKnownRipple) {
  // residual = g_a(x) d2 + g_v(x) d1 with g = s sin + c cos + b of the pitch, from random rows
  constexpr double pitch = 32000.0, origin = 1000.0, pi = 3.141592653589793;
  const auto ga = [&](double x) {
    const double th = 2 * pi * (x - origin) / pitch;
    return 0.3 * std::sin(th) - 0.1 * std::cos(th) + 0.05;
  };
  const auto gv = [&](double x) { return -0.02 * std::sin(2 * pi * (x - origin) / pitch) + 0.01; };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> where(-20000.0, 60000.0), dd(-50.0, 50.0);
  ptp::design::RippleFit<64> fit(pitch, origin);
  ptp::RippleFeedforwardParams<64> p;
  EXPECT_EQ(fit.solve(p), ptp::Status::not_ready);  // no rows yet
  for (int k = 0; k < 400; ++k) {
    const double x = where(rng), d1 = dd(rng), d2 = dd(rng);
    ASSERT_EQ(fit.add(x, d1, d2, ga(x) * d2 + gv(x) * d1), ptp::Status::ok);
  }
  EXPECT_EQ(fit.add(std::nan(""), 1.0, 1.0, 0.0), ptp::Status::not_finite);
  ASSERT_EQ(fit.solve(p), ptp::Status::ok);
  EXPECT_EQ(p.pitch_counts, pitch);
  EXPECT_EQ(p.origin_counts, origin);
  for (std::size_t i = 0; i < 64; ++i) {
    const double x = origin + pitch * static_cast<double>(i) / 64.0;
    EXPECT_NEAR(p.accel_gain[i], ga(x), 1e-6) << i;
    EXPECT_NEAR(p.rate_gain[i], gv(x), 1e-6) << i;
  }
  EXPECT_NEAR(ptp::design::RippleFit<64>::amplitude(p, true), std::hypot(0.3, 0.1), 2e-3);

  // the block then applies the fitted gain between its points
  ptp::RippleFeedforward<double, 64> b;
  ASSERT_EQ(b.set_params(p), ptp::Status::ok);
  EXPECT_NEAR(b.accel_gain_at(pos(-5000.0)), ga(-5000.0), 3e-3);  // linear between points 1/64 apart

  ptp::design::RippleFit<64> bad(0.0);
  EXPECT_EQ(bad.add(0.0, 1.0, 1.0, 0.0), ptp::Status::invalid_parameter);
  EXPECT_EQ(bad.solve(p), ptp::Status::invalid_parameter);
}

}  // namespace
