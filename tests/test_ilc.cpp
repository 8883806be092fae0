// SPDX-License-Identifier: MIT
// Ilc: against hand-computed values, for float, double and Q15.16.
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

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class IlcTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(IlcTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

std::vector<double> ilc_energy(double kp, double k, std::size_t tau, double cutoff, int cycles) {
  constexpr std::size_t N = 200;
  ptp::Ilc<double, N, 2> ilc;
  EXPECT_EQ(ilc.set_params({.k = k,
                            .tau_samples = static_cast<std::uint32_t>(tau),
                            .cutoff_hz = cutoff,
                            .sample_rate_hz = 1000.0,
                            .divergence_cycles = 0}),  // the learning law itself, unguarded
            ptp::Status::ok);
  std::vector<double> energy;
  for (int c = 0; c < cycles; ++c) {
    ilc.begin_cycle();
    double x = 0, u_prev = 0, en = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double tt = static_cast<double>(i) / 100.0;
      const double xr = i < 20 ? 0.0 : (tt > 1.2 ? 1.0 : std::pow(std::sin(1.5707963 * (tt - 0.2)), 2));
      const double e = xr - x;
      en += e * e;
      const double u = kp * e + ilc.step(e);
      x += 1e-3 * u_prev;
      u_prev = u;
    }
    (void)ilc.end_cycle();
    energy.push_back(en);
  }
  return energy;
}

TYPED_TEST(IlcTest, IlcUpdateByHand) {
  using T = TypeParam;
  ptp::Ilc<T, 5, 1> ilc;
  EXPECT_EQ(ilc.end_cycle(), ptp::Status::not_ready);
  EXPECT_EQ(ilc.set_params({.k = 0.0, .tau_samples = 1, .sample_rate_hz = 1000.0}),
            ptp::Status::invalid_parameter);  // k <= 0
  EXPECT_EQ(ilc.set_params({.k = 0.5, .tau_samples = 5, .sample_rate_hz = 1000.0}),
            ptp::Status::out_of_range);  // tau beyond the cycle
  ASSERT_EQ(ilc.set_params({.k = 0.5, .tau_samples = 2, .sample_rate_hz = 1000.0}),
            ptp::Status::ok);  // no band filter
  ilc.begin_cycle();
  const double e1[] = {1, 2, 3, 4, 5};
  for (double e : e1) EXPECT_EQ(ilc.step(t<T>(e)), T{});  // first cycle: v^ = 0
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
  // v^(t) = 0.5 e(t + 2), e beyond the end held at e(4) = 5: 1.5, 2, 2.5, 2.5, 2.5
  const double want[] = {1.5, 2.0, 2.5, 2.5, 2.5};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i], tol<T>());
  ilc.begin_cycle();
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(d(ilc.step(t<T>(-2.0))), want[i], tol<T>());
  EXPECT_NEAR(d(ilc.step(t<T>(9.0))), 2.5, tol<T>());  // past the cycle: holds v^(N-1), records nothing
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i] - 1.0, tol<T>());
  EXPECT_EQ(ilc.cycles(), 2u);
  ilc.reset();
  EXPECT_EQ(ilc.feedforward(0), T{});
}

// The learning window: only the first window_samples samples learn; beyond them v^ keeps what it
// has (here the preload), cycle after cycle. Refused beyond the capacity, carried by adopt().
TYPED_TEST(IlcTest, OnlyTheWindowLearns) {
  using T = TypeParam;
  ptp::Ilc<T, 5, 1> ilc;
  EXPECT_EQ(ilc.set_params({.k = 0.5, .sample_rate_hz = 1000.0, .window_samples = 6}),
            ptp::Status::out_of_range);
  EXPECT_STREQ(ilc.last_error().field, "window_samples");
  ASSERT_EQ(ilc.set_params({.k = 0.5, .tau_samples = 1, .sample_rate_hz = 1000.0, .window_samples = 3}),
            ptp::Status::ok);  // no band filter: the update is exact
  const std::array<double, 5> v0{0.0, 0.0, 0.0, 0.25, -0.5};
  ASSERT_EQ(ilc.preload(v0), ptp::Status::ok);
  for (int c = 1; c <= 2; ++c) {
    ilc.begin_cycle();
    for (double e : {1.0, 2.0, 3.0, 4.0, 5.0}) (void)ilc.step(t<T>(e));
    ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
    // v^(t) += 0.5 e(t + 1) for t < 3: 1, 1.5, 2 per cycle; t = 3, 4 keep the preload
    const double want[] = {1.0 * c, 1.5 * c, 2.0 * c, 0.25, -0.5};
    for (std::size_t i = 0; i < 5; ++i)
      EXPECT_NEAR(d(ilc.feedforward(i)), want[i], tol<T>(4)) << c << " " << i;
  }
  // the window is part of the learning law adopt() hands over; 0 learns the whole cycle (eq. 4)
  ptp::Ilc<T, 5, 1> whole;
  ASSERT_EQ(whole.set_params({.k = 0.5, .tau_samples = 1, .sample_rate_hz = 1000.0}), ptp::Status::ok);
  ASSERT_EQ(whole.adopt(ilc.coefficients()), ptp::Status::ok);
  whole.begin_cycle();
  for (double e : {1.0, 2.0, 3.0, 4.0, 5.0}) (void)whole.step(t<T>(e));
  ASSERT_EQ(whole.end_cycle(), ptp::Status::ok);
  EXPECT_NEAR(d(whole.feedforward(2)), 2.0, tol<T>(4));
  EXPECT_EQ(whole.feedforward(3), T{});
  ASSERT_EQ(whole.set_params({.k = 0.5, .tau_samples = 1, .sample_rate_hz = 1000.0, .window_samples = 0}),
            ptp::Status::ok);
  whole.begin_cycle();
  for (double e : {1.0, 2.0, 3.0, 4.0, 5.0}) (void)whole.step(t<T>(e));
  ASSERT_EQ(whole.end_cycle(), ptp::Status::ok);
  EXPECT_NEAR(d(whole.feedforward(3)), 2.5, tol<T>(4));  // 0.5 e(4)
}

TYPED_TEST(IlcTest, PreloadIsAWarmStartBetweenCycles) {
  using T = TypeParam;
  ptp::Ilc<T, 5, 1> ilc;
  ASSERT_EQ(ilc.set_params({.k = 0.5, .tau_samples = 0, .sample_rate_hz = 1000.0}), ptp::Status::ok);
  const std::array<double, 3> v{1.0, -2.0, 3.5};
  ASSERT_EQ(ilc.preload(v), ptp::Status::ok);
  ilc.begin_cycle();
  const double want[] = {1.0, -2.0, 3.5, 0.0, 0.0};  // the rest of the memory is 0
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(d(ilc.step(t<T>(1.0))), want[i], tol<T>(4)) << i;
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);  // learning goes on from the preloaded v^
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i] + 0.5, tol<T>(4)) << i;
  EXPECT_EQ(ilc.cycles(), 1u);
  // refused, changing nothing: mid-cycle, too long, NaN, beyond what T holds
  ilc.begin_cycle();
  (void)ilc.step(T{});
  EXPECT_EQ(ilc.preload(v), ptp::Status::not_ready);
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
  const std::array<double, 6> too_long{};
  EXPECT_EQ(ilc.preload(too_long), ptp::Status::out_of_range);
  const std::array<double, 2> nan{1.0, std::nan("")};
  EXPECT_EQ(ilc.preload(nan), ptp::Status::not_finite);
  const std::array<double, 1> huge{1e300};
  EXPECT_EQ(ilc.preload(huge), ptp::Status::out_of_range);
  EXPECT_NEAR(d(ilc.feedforward(0)), 1.5, tol<T>(4));  // 1 + 0.5, then + 0.5 e(0) = 0 of the second cycle
}

TYPED_TEST(IlcTest, IlcPeriodicWraps) {
  using T = TypeParam;
  ptp::Ilc<T, 4, 1> ilc;
  ASSERT_EQ(ilc.set_params({.k = 1.0, .tau_samples = 1, .sample_rate_hz = 1000.0, .periodic = true}),
            ptp::Status::ok);
  for (double e : {1.0, 2.0, 3.0, 4.0}) (void)ilc.step(t<T>(e));
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
  const double want[] = {2, 3, 4, 1};  // e(t + 1) with the ring wrapping to the start
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i], tol<T>());
  // a 4-sample cycle in a capacity of 9 wraps at its own end, tau 3 as well
  ptp::Ilc<T, 9, 1> longer;
  ASSERT_EQ(longer.set_params(
                {.k = 1.0, .tau_samples = 3, .cycle_samples = 4, .sample_rate_hz = 1000.0, .periodic = true}),
            ptp::Status::ok);
  for (double e : {1.0, 2.0, 3.0, 4.0}) (void)longer.step(t<T>(e));
  ASSERT_EQ(longer.end_cycle(), ptp::Status::ok);
  const double want3[] = {4, 1, 2, 3, 3, 3, 3, 3, 3};
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(d(longer.feedforward(i)), want3[i], tol<T>()) << i;
}

// The learning filter: k sum_i shape[i] e(t + tau - i), by hand at the cycle's end (held) and in
// a periodic cycle (wrapped); a shape of zeros is eq. 4 bit for bit; one tap on LearningTaps 1 is
// folded into k; taps behind t or beyond the block's, and a negative DC gain, are refused.
TYPED_TEST(IlcTest, LearningFilterByHand) {
  using T = TypeParam;
  const double e1[] = {1, 2, 4, 8, 16, 32};
  const auto learned = [&](auto& ilc, const ptp::IlcParams& p) {
    EXPECT_EQ(ilc.set_params(p), ptp::Status::ok);
    ilc.begin_cycle();
    for (double e : e1) (void)ilc.step(t<T>(e));
    EXPECT_EQ(ilc.end_cycle(), ptp::Status::ok);
    std::vector<double> v;
    for (std::size_t i = 0; i < 6; ++i) v.push_back(d(ilc.feedforward(i)));
    return v;
  };
  ptp::IlcParams p{.k = 0.5, .tau_samples = 2, .sample_rate_hz = 1000.0};
  p.learning_shape[0] = 1.0;
  p.learning_shape[1] = -0.5;
  p.learning_shape[2] = 0.25;
  ptp::Ilc<T, 6, 1, ptp::ilc::InPlace, 4> ilc;
  const auto v = learned(ilc, p);
  for (std::size_t tt = 0; tt < 6; ++tt) {  // e beyond the cycle held at e(5) = 32
    const auto e = [&](std::size_t i) { return i < 6 ? e1[i] : 32.0; };
    const double want = 0.5 * (e(tt + 2) - 0.5 * e(tt + 1) + 0.25 * e(tt));
    EXPECT_NEAR(v[tt], want, tol<T>(4)) << tt;
  }
  p.periodic = true;
  ptp::Ilc<T, 6, 1, ptp::ilc::InPlace, 4> ring;
  const auto w = learned(ring, p);
  for (std::size_t tt = 0; tt < 6; ++tt) {
    const auto e = [&](std::size_t i) { return e1[i % 6]; };
    EXPECT_NEAR(w[tt], 0.5 * (e(tt + 2) - 0.5 * e(tt + 1) + 0.25 * e(tt)), tol<T>(4)) << tt;
  }
  // zeros: eq. 4, the same bits as the block without a filter
  ptp::IlcParams eq4{.k = 0.5, .tau_samples = 2, .cutoff_hz = 100.0, .sample_rate_hz = 1000.0};
  ptp::Ilc<T, 6, 1, ptp::ilc::InPlace, 4> with;
  ptp::Ilc<T, 6, 1> without;
  EXPECT_EQ(learned(with, eq4), learned(without, eq4));
  // one tap on a block without a filter: the gain folded into k
  ptp::IlcParams one = eq4;
  one.learning_shape[0] = 2.0;
  ptp::Ilc<T, 6, 1> folded;
  ptp::IlcParams twice = eq4;
  twice.k = 1.0;
  ptp::Ilc<T, 6, 1> plain;
  EXPECT_EQ(learned(folded, one), learned(plain, twice));
  // refused, naming the tap: behind t (i > tau), beyond the block's LearningTaps
  ptp::IlcParams behind = p;
  behind.learning_shape[3] = 0.1;
  EXPECT_EQ(with.set_params(behind), ptp::Status::inconsistent);
  EXPECT_EQ(with.last_error().index, 3);
  ptp::IlcParams many = p;
  many.tau_samples = 5;
  many.learning_shape[4] = 0.1;
  EXPECT_EQ(with.set_params(many), ptp::Status::out_of_range);
  EXPECT_STREQ(with.last_error().field, "learning_shape");
  EXPECT_EQ(with.last_error().index, 4);
  // a negative DC gain (the taps' sum) would grow a constant error each cycle: refused, with one
  // tap folded into k as well; a sum of 0 (D-type) is allowed
  ptp::IlcParams negative = eq4;
  negative.learning_shape[0] = -1.0;
  EXPECT_EQ(folded.set_params(negative), ptp::Status::inconsistent);
  EXPECT_STREQ(folded.last_error().field, "learning_shape");
  negative.learning_shape[1] = 0.5;
  EXPECT_EQ(with.set_params(negative), ptp::Status::inconsistent);
  ptp::IlcParams d_type = eq4;
  d_type.learning_shape[0] = 1.0;
  d_type.learning_shape[1] = -1.0;
  EXPECT_EQ(with.set_params(d_type), ptp::Status::ok);
  // a retune keeps the filter: adopt() carries the taps
  ptp::Ilc<T, 6, 1, ptp::ilc::InPlace, 4> staged, live;
  ASSERT_EQ(staged.set_params(p), ptp::Status::ok);
  ASSERT_EQ(live.set_params(eq4), ptp::Status::ok);
  ASSERT_EQ(live.adopt(staged.coefficients()), ptp::Status::ok);
  live.begin_cycle();
  for (double e : e1) (void)live.step(t<T>(e));
  ASSERT_EQ(live.end_cycle(), ptp::Status::ok);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(d(live.feedforward(i)), w[i]) << i;
}

TEST(IlcConvergence, ErrorEnergyFallsEveryCycleWhenConditionHolds) {
  const auto e = ilc_energy(50.0, 50.0, 2, 100.0, 12);
  for (std::size_t i = 1; i < e.size(); ++i) EXPECT_LT(e[i], e[i - 1]) << "cycle " << i + 1;
  EXPECT_LT(e.back(), 1e-3 * e.front());
}

TEST(IlcConvergence, ErrorEnergyGrowsWhenConditionIsViolated) {
  // k = 6 Kp > 2 Kp cos(w tau) at every frequency: eq. 10 fails everywhere (and eq. 9 where
  // Kp |G| >> 1, i.e. at the low frequencies that dominate the error)
  const auto e = ilc_energy(50.0, 300.0, 2, 0.0, 12);
  for (std::size_t i = 1; i < e.size(); ++i) EXPECT_GT(e[i], e[i - 1]) << "cycle " << i + 1;
  EXPECT_GT(e.back(), 1e6 * e.front());
}

// ilc::Background: the update computed from the main loop while the interrupt keeps stepping
// (here: dwell samples between the cycle's end and the update) gives exactly the in-place
// learning, for every scalar type, when each update is adopted at the next begin_cycle().
template <class L>
std::vector<double> run_learning(L& ilc, bool background, int cycles, std::size_t N = L::capacity) {
  std::vector<double> ff;
  for (int c = 0; c < cycles; ++c) {
    ilc.begin_cycle();
    double x = 0, u_prev = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double xr = i < 8 ? 0.0 : 1.0 - std::exp(-static_cast<double>(i - 8) / 6.0);
      const double e = xr - x;
      const double u = 2.0 * e + d(ilc.step(t<decltype(ilc.output())>(e)));
      x += 0.2 * u_prev;
      u_prev = u;
    }
    if constexpr (requires { ilc.update_in_background(); }) {
      for (int k = 0; k < 7; ++k) (void)ilc.step(t<decltype(ilc.output())>(0.5));  // dwell: not recorded
      EXPECT_EQ(ilc.update_in_background(), ptp::Status::ok);
      EXPECT_TRUE(ilc.update_pending());
    } else {
      EXPECT_FALSE(background);
      EXPECT_EQ(ilc.end_cycle(), ptp::Status::ok);
    }
    for (std::size_t i = 0; i < N; ++i) ff.push_back(d(ilc.feedforward(i)));
  }
  return ff;
}

TYPED_TEST(IlcTest, BackgroundUpdateLearnsAsInPlace) {
  using T = TypeParam;
  const ptp::IlcParams p{.k = 0.6, .tau_samples = 2, .cutoff_hz = 40.0, .sample_rate_hz = 1000.0};
  auto in_place = ptp::test::configured<ptp::Ilc<T, 48, 1>>(p);
  auto bg = ptp::test::configured<ptp::Ilc<T, 48, 1, ptp::ilc::Background>>(p);
  const auto a = run_learning(in_place, false, 6);
  // the background Ilc's feedforward() is the v^ in use: the update shows after begin_cycle()
  std::vector<double> b;
  for (int c = 0; c < 6; ++c) {
    auto one = run_learning(bg, true, 1);
    (void)one;
    bg.begin_cycle();  // adopt (run_learning's next begin_cycle() would do the same)
    for (std::size_t i = 0; i < 48; ++i) b.push_back(d(bg.feedforward(i)));
  }
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(a[i], b[i]) << "sample " << i % 48 << " cycle " << i / 48;
  double learned = 0.0;
  for (const double v : a) learned = std::fmax(learned, std::fabs(v));
  EXPECT_GT(learned, 0.1);  // it learned something
  EXPECT_EQ(bg.cycles(), 6u);
}

// The hand-over rules: nothing to update before a cycle is recorded or twice for one cycle;
// the interrupt keeps the old v^ until begin_cycle(); an update asked for after a new cycle
// began is refused (its record is being overwritten) and recording goes on.
TYPED_TEST(IlcTest, BackgroundHandOver) {
  using T = TypeParam;
  auto ilc = ptp::test::configured<ptp::Ilc<T, 8, 1, ptp::ilc::Background>>(
      {.k = 1.0, .tau_samples = 0, .sample_rate_hz = 1000.0});
  for (int i = 0; i < 5; ++i) (void)ilc.step(t<T>(0.25));
  EXPECT_EQ(ilc.update_in_background(), ptp::Status::not_ready);  // the cycle is not complete
  for (int i = 0; i < 3; ++i) (void)ilc.step(t<T>(0.25));
  EXPECT_EQ(ilc.update_in_background(), ptp::Status::ok);
  EXPECT_EQ(ilc.update_in_background(), ptp::Status::not_ready);  // the same cycle again
  EXPECT_NEAR(d(ilc.step(t<T>(0.0))), 0.0, tol<T>());             // still the old v^ (0)
  EXPECT_NEAR(d(ilc.feedforward(3)), 0.0, tol<T>());
  ilc.begin_cycle();  // the interrupt adopts it
  EXPECT_FALSE(ilc.update_pending());
  EXPECT_NEAR(d(ilc.feedforward(3)), 0.25, tol<T>());
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(d(ilc.step(t<T>(0.5))), 0.25, tol<T>());
  ilc.begin_cycle();  // no update was made for that cycle: v^ stays
  EXPECT_NEAR(d(ilc.feedforward(3)), 0.25, tol<T>());
  (void)ilc.step(t<T>(1.0));
  EXPECT_EQ(ilc.update_in_background(), ptp::Status::not_ready);  // the record is live
  for (int i = 0; i < 7; ++i) (void)ilc.step(t<T>(1.0));
  EXPECT_EQ(ilc.update_in_background(), ptp::Status::ok);  // that cycle was recorded in full
  ilc.begin_cycle();
  EXPECT_NEAR(d(ilc.feedforward(3)), 1.25, tol<T>());
}

// A cycle shorter than the capacity, set at run time, learns exactly what an Ilc compiled for
// that length learns (point to point and periodic, in place and in the background), and v^
// beyond it holds the last learned value.
TYPED_TEST(IlcTest, RunTimeCycleLearnsAsACompiledOne) {
  using T = TypeParam;
  for (const bool periodic : {false, true}) {
    const ptp::IlcParams p{
        .k = 0.6, .tau_samples = 3, .cutoff_hz = 40.0, .sample_rate_hz = 1000.0, .periodic = periodic};
    ptp::IlcParams longer = p;
    longer.cycle_samples = 40;
    auto compiled = ptp::test::configured<ptp::Ilc<T, 40, 1>>(p);
    auto run_time = ptp::test::configured<ptp::Ilc<T, 64, 1>>(longer);
    auto bg = ptp::test::configured<ptp::Ilc<T, 64, 1, ptp::ilc::Background>>(longer);
    EXPECT_EQ(run_time.cycle_samples(), 40u);
    const auto a = run_learning(compiled, false, 5);
    const auto b = run_learning(run_time, false, 5, 40);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(a[i], b[i]) << "periodic " << periodic << " sample " << i % 40 << " cycle " << i / 40;
    for (std::size_t i = 40; i < 64; ++i) EXPECT_EQ(run_time.feedforward(i), run_time.feedforward(39));
    for (int c = 0; c < 5; ++c) {
      (void)run_learning(bg, true, 1, 40);
      bg.begin_cycle();
    }
    for (std::size_t i = 0; i < 64; ++i) ASSERT_EQ(bg.feedforward(i), run_time.feedforward(i)) << i;
    EXPECT_GT(std::fabs(d(run_time.feedforward(20))), 0.05);  // it learned something
  }
}

// A new length waits for the next cycle start; a longer cycle starts from the held v^, so its
// output is the shorter cycle's and then the hold; invalid lengths are refused when set.
TYPED_TEST(IlcTest, CycleLengthChangesAtACycleStart) {
  using T = TypeParam;
  ptp::Ilc<T, 16, 1> ilc;
  const ptp::IlcParams p{.k = 1.0, .tau_samples = 0, .cycle_samples = 4, .sample_rate_hz = 1000.0};
  ASSERT_EQ(ilc.set_params(p), ptp::Status::ok);
  EXPECT_EQ(ilc.cycle_samples(), 4u);                                  // the cycle had not begun: at once
  for (double e : {1.0, 2.0, 3.0, 4.0, 9.0}) (void)ilc.step(t<T>(e));  // the 5th is past the end
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
  const double want[] = {1, 2, 3, 4, 4, 4, 4, 4};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i], tol<T>()) << i;
  (void)ilc.step(t<T>(0.5));
  ptp::IlcParams six = p;
  six.cycle_samples = 6;
  ASSERT_EQ(ilc.set_params(six), ptp::Status::ok);
  EXPECT_EQ(ilc.cycle_samples(), 4u);                     // inside a cycle: not yet
  for (int i = 0; i < 5; ++i) (void)ilc.step(t<T>(0.5));  // 3 more recorded, 2 past the end
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);            // learns the 4-sample cycle
  EXPECT_EQ(ilc.cycle_samples(), 6u);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i] + 0.5, tol<T>()) << i;
  for (int i = 0; i < 6; ++i) (void)ilc.step(t<T>(-1.0));
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);  // all six samples learned
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i] - 0.5, tol<T>()) << i;

  ptp::IlcParams bad = p;
  bad.cycle_samples = 1;
  EXPECT_EQ(ilc.set_params(bad), ptp::Status::out_of_range);
  bad.cycle_samples = 17;  // beyond the capacity
  EXPECT_EQ(ilc.set_params(bad), ptp::Status::out_of_range);
  EXPECT_STREQ(ilc.last_error().field, "cycle_samples");
  bad.cycle_samples = 4;
  bad.tau_samples = 4;  // tau must stay inside the cycle
  EXPECT_EQ(ilc.set_params(bad), ptp::Status::out_of_range);
  EXPECT_STREQ(ilc.last_error().field, "tau_samples");
  EXPECT_EQ(ilc.cycle_samples(), 6u);  // a refused set changes nothing
}

// The divergence guard compares the peaks |e| of cycles of one length: a new length re-arms it,
// growth counts only 4x above the least peak (Ilc::divergence_ratio), and then freezes learning.
TYPED_TEST(IlcTest, TheDivergenceGuardRestartsAtANewLength) {
  using T = TypeParam;
  ptp::Ilc<T, 16, 1> ilc;
  ptp::IlcParams p{
      .k = 0.01, .tau_samples = 0, .cycle_samples = 4, .sample_rate_hz = 1000.0, .divergence_cycles = 1};
  ASSERT_EQ(ilc.set_params(p), ptp::Status::ok);
  const auto cycle = [&](std::size_t n, double e) {
    for (std::size_t i = 0; i < n; ++i) (void)ilc.step(t<T>(i == n / 2 ? e : 0.5 * e));
    return ilc.end_cycle();
  };
  EXPECT_EQ(cycle(4, 0.1), ptp::Status::ok);
  EXPECT_EQ(cycle(4, 0.1), ptp::Status::ok);  // the same peak: not growing
  p.cycle_samples = 8;
  ASSERT_EQ(ilc.set_params(p), ptp::Status::ok);
  EXPECT_EQ(cycle(8, 0.5), ptp::Status::ok);  // 5x the old length's peak: re-armed, not growth
  EXPECT_EQ(cycle(8, 1.5), ptp::Status::ok);  // grew, but only 3x the least peak
  EXPECT_FALSE(ilc.frozen());
  EXPECT_EQ(cycle(8, 2.5), ptp::Status::diverging);  // grew, 5x the least peak
  EXPECT_TRUE(ilc.frozen());
  ilc.unfreeze();
  EXPECT_EQ(cycle(8, 2.5), ptp::Status::ok);  // re-armed: the first peak again
}

// The default guard (3 cycles, 4x) never trips on an error at its noise floor, whose peak goes
// up and down from cycle to cycle (a rule of "n cycles of growth" alone trips there: four
// rising peaks in a row come once in 24 cycles), and trips within a few cycles of real growth.
TYPED_TEST(IlcTest, TheDefaultGuardIgnoresNoiseAndCatchesGrowth) {
  using T = TypeParam;
  ptp::Ilc<T, 64, 1> ilc;
  ASSERT_EQ(ilc.set_params({.k = 0.001, .tau_samples = 1, .sample_rate_hz = 1000.0}), ptp::Status::ok);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  int rising_runs = 0, rising = 0;
  double last = 0.0, least = 1.0;
  for (int c = 0; c < 2000; ++c) {
    double peak = 0.0;
    for (std::size_t i = 0; i < 64; ++i) {
      const double e = noise(rng);
      peak = std::max(peak, std::abs(e));
      (void)ilc.step(t<T>(e));
    }
    rising = peak > last ? rising + 1 : 0;
    if (rising == 3) ++rising_runs;
    last = peak;
    least = std::min(least, peak);
    ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok) << "cycle " << c;
  }
  EXPECT_GT(rising_runs, 20);  // the noise did rise for three cycles in a row, many times
  // then an error growing 1.5x per cycle: the guard counts from its first peak above 4x the least
  int frozen_at = -1, first_above = -1;
  double amplitude = 0.01;
  for (int c = 0; c < 40 && frozen_at < 0; ++c, amplitude *= 1.5) {
    double peak = 0.0;
    for (std::size_t i = 0; i < 64; ++i) {
      const double e = amplitude * std::sin(0.3 * static_cast<double>(i));
      peak = std::max(peak, std::abs(e));
      (void)ilc.step(t<T>(e));
    }
    if (first_above < 0 && peak > 4.0 * least) first_above = c;
    least = std::min(least, peak);  // the growth starts below the noise's peaks
    if (ilc.end_cycle() == ptp::Status::diverging) frozen_at = c;
  }
  ASSERT_GE(first_above, 1);
  EXPECT_EQ(frozen_at, first_above + 2);  // the third growing cycle above 4x the least
  EXPECT_TRUE(ilc.frozen());
}

// ilc::Background: the main loop sets the new length; the interrupt adopts it at begin_cycle(),
// and the update learns each recorded cycle with the length it was recorded with.
TYPED_TEST(IlcTest, BackgroundCycleLengthChangesAtBeginCycle) {
  using T = TypeParam;
  auto ilc = ptp::test::configured<ptp::Ilc<T, 16, 1, ptp::ilc::Background>>(
      {.k = 1.0, .tau_samples = 0, .cycle_samples = 4, .sample_rate_hz = 1000.0});
  ilc.begin_cycle();
  EXPECT_EQ(ilc.cycle_samples(), 4u);
  for (double e : {1.0, 2.0, 3.0, 4.0}) (void)ilc.step(t<T>(e));  // recorded: 4 samples
  ptp::IlcParams six{.k = 1.0, .tau_samples = 0, .cycle_samples = 6, .sample_rate_hz = 1000.0};
  ASSERT_EQ(ilc.set_params(six), ptp::Status::ok);  // from the main loop, between cycles
  EXPECT_EQ(ilc.cycle_samples(), 4u);               // the interrupt has not begun a cycle yet
  ASSERT_EQ(ilc.update_in_background(), ptp::Status::ok);
  ilc.begin_cycle();  // adopts the update and the length
  EXPECT_EQ(ilc.cycle_samples(), 6u);
  const double want[] = {1, 2, 3, 4, 4, 4, 4};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i], tol<T>()) << i;
  for (int i = 0; i < 5; ++i) (void)ilc.step(t<T>(0.5));
  EXPECT_EQ(ilc.update_in_background(), ptp::Status::not_ready);  // 5 of 6 samples: not complete
  (void)ilc.step(t<T>(0.5));
  ASSERT_EQ(ilc.update_in_background(), ptp::Status::ok);
  ilc.begin_cycle();
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i] + 0.5, tol<T>()) << i;
  EXPECT_NEAR(d(ilc.feedforward(6)), 4.5, tol<T>());  // held beyond the six
}

}  // namespace
