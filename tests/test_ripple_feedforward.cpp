// SPDX-License-Identifier: MIT
// RippleFeedforward and design::RippleFit: hand values, the period's wrap on both sides of the
// origin, refused parameters, and a fit that recovers a known ripple; float, double and Q15.16.
#include <ptp/design/ripple_fit.hpp>
#include <ptp/fixed.hpp>
#include <ptp/lookahead_queue.hpp>
#include <ptp/p_control.hpp>
#include <ptp/position_loop.hpp>
#include <ptp/ripple_feedforward.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class RippleFeedforwardTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(RippleFeedforwardTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

// four points over a pitch of 8: point i at 2 i
ptp::RippleFeedforwardParams<4> hand_params() {
  ptp::RippleFeedforwardParams<4> p;
  p.pitch = 8.0;
  p.origin = 0.0;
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
  for (const auto& [x, g] : cases) EXPECT_NEAR(d(b.accel_gain_at(t<T>(x))), g, tol<T>(4)) << "x = " << x;
  EXPECT_NEAR(d(b.rate_gain_at(t<T>(6.0))), -0.5, tol<T>(1));
  EXPECT_NEAR(d(b.rate_gain_at(t<T>(7.0))), 0.0, tol<T>(1));  // halfway from -0.5 back to 0.5
}

TYPED_TEST(RippleFeedforwardTest, StepTakesTheDifferencesAtTheLead) {
  using T = TypeParam;
  auto b = ptp::test::configured<ptp::RippleFeedforward<T, 4, 1>>(hand_params());
  using Q = ptp::LookaheadQueue<T, 2, 2>;  // x_r(k - 1) ... x_r(k + 2)
  Q q;
  q.prime(t<T>(0.0));
  for (double x : {0.0, 1.0, 3.0, 6.0}) q.push(t<T>(x));  // x_r(k-1) 0, x_r(k) 1, x_r(k+1) 3, x_r(k+2) 6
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
  EXPECT_NEAR(d(loop.step(q, t<T>(1.0))), 3.5, tol<T>(4));
}

TYPED_TEST(RippleFeedforwardTest, RefusedParametersChangeNothing) {
  using T = TypeParam;
  auto b = ptp::test::configured<ptp::RippleFeedforward<T, 4>>(hand_params());
  auto p = hand_params();
  p.pitch = 0.0;
  EXPECT_EQ(b.set_params(p), ptp::Status::invalid_parameter);
  EXPECT_STREQ(b.last_error().field, "pitch");
  p = hand_params();
  p.accel_gain[2] = std::nan("");
  EXPECT_TRUE(ptp::is_error(b.set_params(p)));
  EXPECT_STREQ(b.last_error().field, "accel_gain");
  EXPECT_EQ(b.last_error().index, 2);
  p = hand_params();
  p.origin = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(ptp::is_error(b.set_params(p)));
  EXPECT_NEAR(d(b.accel_gain_at(t<T>(3.0))), 2.5, tol<T>(4));  // the accepted tables stay
}

TEST(RippleFeedforward, Q15RefusesAPhaseScaleItCannotHold) {
  ptp::RippleFeedforward<ptp::q15, 4> b;
  auto p = hand_params();
  p.accel_gain = {0.1, 0.2, 0.3, 0.4};
  p.rate_gain = {};
  p.pitch = 2.0;  // 4 points per 2: a scale of 2, beyond Q15
  EXPECT_EQ(b.set_params(p), ptp::Status::out_of_range);
  EXPECT_STREQ(b.last_error().field, "pitch");
  EXPECT_FALSE(b.ready());
  p.pitch = 8.0;  // 0.5 per pos: fits
  EXPECT_EQ(b.set_params(p), ptp::Status::ok);
  EXPECT_NEAR(ptp::to_double(b.accel_gain_at(ptp::q15(0.5))), 0.1 + 0.25 * 0.1, 1e-3);
}

TEST(RippleFeedforward, AFloatPhaseBeyondItsRangeIsDefined) {
  // the queue bounds its samples to +-2^40, far more points than an int32 holds: the phase
  // is taken as 0 there (point 0), never an undefined conversion (UBSan would stop here)
  auto p = hand_params();
  p.pitch = 1e-3;
  ptp::RippleFeedforward<float, 4> b;
  ASSERT_EQ(b.set_params(p), ptp::Status::ok);
  EXPECT_EQ(b.accel_gain_at(1e12f), 1.0f);
  EXPECT_EQ(b.accel_gain_at(-1e12f), 1.0f);
  EXPECT_TRUE(std::isfinite(b.accel_gain_at(std::numeric_limits<float>::max())));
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
  std::uniform_real_distribution<double> pos(-20000.0, 60000.0), dd(-50.0, 50.0);
  ptp::design::RippleFit<64> fit(pitch, origin);
  ptp::RippleFeedforwardParams<64> p;
  EXPECT_EQ(fit.solve(p), ptp::Status::not_ready);  // no rows yet
  for (int k = 0; k < 400; ++k) {
    const double x = pos(rng), d1 = dd(rng), d2 = dd(rng);
    ASSERT_EQ(fit.add(x, d1, d2, ga(x) * d2 + gv(x) * d1), ptp::Status::ok);
  }
  EXPECT_EQ(fit.add(std::nan(""), 1.0, 1.0, 0.0), ptp::Status::not_finite);
  ASSERT_EQ(fit.solve(p), ptp::Status::ok);
  EXPECT_EQ(p.pitch, pitch);
  EXPECT_EQ(p.origin, origin);
  for (std::size_t i = 0; i < 64; ++i) {
    const double x = origin + pitch * static_cast<double>(i) / 64.0;
    EXPECT_NEAR(p.accel_gain[i], ga(x), 1e-6) << i;
    EXPECT_NEAR(p.rate_gain[i], gv(x), 1e-6) << i;
  }
  EXPECT_NEAR(ptp::design::RippleFit<64>::amplitude(p, true), std::hypot(0.3, 0.1), 2e-3);

  // the block then applies the fitted gain between its points
  ptp::RippleFeedforward<double, 64> b;
  ASSERT_EQ(b.set_params(p), ptp::Status::ok);
  EXPECT_NEAR(b.accel_gain_at(-5000.0), ga(-5000.0), 3e-3);  // linear between points 1/64 apart

  ptp::design::RippleFit<64> bad(0.0);
  EXPECT_EQ(bad.add(0.0, 1.0, 1.0, 0.0), ptp::Status::invalid_parameter);
  EXPECT_EQ(bad.solve(p), ptp::Status::invalid_parameter);
}

}  // namespace
