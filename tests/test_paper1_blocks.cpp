// Paper 1 blocks against hand-computed values, for float, double and Q15.16.
#include <ptp/fir.hpp>
#include <ptp/fir_increment.hpp>
#include <ptp/ilc.hpp>
#include <ptp/lookahead_queue.hpp>
#include <ptp/one_pole_tail.hpp>
#include <ptp/p_control.hpp>
#include <ptp/position_loop.hpp>
#include <ptp/sliding_mode.hpp>
#include <ptp/zero_phase_lowpass.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class Paper1Blocks : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(Paper1Blocks, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(Paper1Blocks, PControl) {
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

TYPED_TEST(Paper1Blocks, LookaheadQueueWindowAndHold) {
  using T = TypeParam;
  ptp::LookaheadQueue<T, 3, 2> q;  // x_r(k-2) ... x_r(k+2)
  q.prime(t<T>(5.0));
  for (int j = -2; j <= 2; ++j) EXPECT_EQ(q.at(j), t<T>(5.0));
  for (int i = 1; i <= 4; ++i) q.push(t<T>(10.0 * i));
  // five slots, oldest first: 5, 10, 20, 30, 40 -> x_r(k-2) = 5, x_r(k) = 20, x_r(k+2) = 40
  EXPECT_EQ(q.at(-2), t<T>(5.0));
  EXPECT_EQ(q.current(), t<T>(20.0));
  EXPECT_EQ(q.at(2), t<T>(40.0));
  EXPECT_EQ(q.at(7), t<T>(40.0));        // clamps to the newest
  EXPECT_EQ(q.at(-9), t<T>(5.0));        // and to the oldest
  for (int i = 0; i < 5; ++i) q.hold();  // past the trajectory's end: holds the final value
  for (int j = -2; j <= 2; ++j) EXPECT_EQ(q.at(j), t<T>(40.0));
}

TYPED_TEST(Paper1Blocks, FirEq13HandComputed) {
  using T = TypeParam;
  ptp::Fir<T, 3, 2> fir;
  ASSERT_EQ(fir.set_params({.w = {1.0, -2.0, 0.5, 3.0, -1.5}}), ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 2> q;
  q.prime(T{});
  for (double x : {1.0, 2.0, 4.0, 8.0, 16.0}) q.push(t<T>(x));
  // w1 x(k-2) + w2 x(k-1) + w3 x(k) + w4 x(k+1) + w5 x(k+2) = 1 - 4 + 2 + 24 - 24 = -1
  EXPECT_NEAR(d(fir.step(q)), -1.0, tol<T>());
  // at rest at x0 the output is x0 * sum(w) (eq. 16 removes it)
  q.prime(t<T>(100.0));
  EXPECT_NEAR(d(fir.step(q)), 100.0 * 1.0, tol<T>(100));
  const ptp::FirParams<5> bad{.w = {1.0, std::nan(""), 0, 0, 0}};
  EXPECT_EQ(fir.set_params(bad), ptp::Status::not_finite);
  EXPECT_NEAR(d(fir.coefficients()[1]), -2.0, tol<T>());  // unchanged
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    EXPECT_EQ(fir.set_params({.w = {1e6, 0, 0, 0, 0}}), ptp::Status::out_of_range);  // beyond Q15.16
  }
}

TYPED_TEST(Paper1Blocks, FirIncrementZeroAtRestAndEquivalentToPositionForm) {
  using T = TypeParam;
  const std::array<double, 4> c{0.5, -1.0, 2.0, 0.25};  // N1 = 2, N2 = 2
  ptp::FirIncrement<T, 2, 2> inc;
  ASSERT_EQ(inc.set_params({.c = c}), ptp::Status::ok);
  // position form with N1 + 1 = 3 past taps: w_i = c_i - c_{i+1} (c_0 = c_5 = 0 at the ends)
  ptp::Fir<T, 3, 2> pos;
  ASSERT_EQ(pos.set_params({.w = {-c[0], c[0] - c[1], c[1] - c[2], c[2] - c[3], c[3]}}), ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 2> q;
  q.prime(t<T>(7.0));
  EXPECT_NEAR(d(inc.step(q)), 0.0, tol<T>());  // zero DC gain by construction
  const double xs[] = {7.0, 9.0, 12.0, 11.0, 20.0, 20.0, 20.0};
  for (double x : xs) {
    q.push(t<T>(x));
    EXPECT_NEAR(d(inc.step(q)), d(pos.step(q)), tol<T>(100));
  }
  // hand value for the last window x(k-2..k+2) = 12, 11, 20, 20, 20: increments at k-1..k+2 are
  // -1, 9, 0, 0 -> 0.5 * (-1) + (-1.0) * 9 = -9.5
  EXPECT_NEAR(d(inc.step(q)), -9.5, tol<T>(10));
}

TYPED_TEST(Paper1Blocks, SlidingModeLayerAndSaturation) {
  using T = TypeParam;
  ptp::SlidingMode<T> smc;
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 0.0, .delta = 8.0, .f_max = 100.0}),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 0.0, .f_max = 100.0}),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = -1.0}),
            ptp::Status::invalid_parameter);
  ASSERT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 100.0}), ptp::Status::ok);
  // first sample: de = 0, p = lambda e = 2 -> 100 * 2/8 = 25
  EXPECT_NEAR(d(smc.step(t<T>(10.0), t<T>(8.0))), 25.0, tol<T>(25));
  // next: reference +3, measurement +1 -> de = 2, e = 4, p = 6 -> 75
  EXPECT_NEAR(d(smc.step(t<T>(13.0), t<T>(9.0))), 75.0, tol<T>(75));
  EXPECT_NEAR(d(smc.surface()), 6.0, tol<T>(6));
  // saturation
  EXPECT_NEAR(d(smc.step(t<T>(100.0), t<T>(9.0))), 100.0, tol<T>(100));
  EXPECT_NEAR(d(smc.step(t<T>(-100.0), t<T>(9.0))), -100.0, tol<T>(100));
  // a moving reference tracked exactly gives de = 0 and e = 0: no output (x_r differenced like x)
  smc.reset();
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(d(smc.step(t<T>(50.0 * k), t<T>(50.0 * k))), 0.0, tol<T>());
}

TYPED_TEST(Paper1Blocks, ZeroPhaseLowpassIsSymmetricWithUnitDcGain) {
  using T = TypeParam;
  ptp::ZeroPhaseLowpass<T, 1> f;
  EXPECT_EQ(f.set_params({.cutoff_hz = 600.0, .sample_rate_hz = 1000.0}),
            ptp::Status::inconsistent);  // above Nyquist
  ASSERT_EQ(f.set_params({.cutoff_hz = 100.0, .sample_rate_hz = 1000.0}), ptp::Status::ok);
  std::array<T, 101> x{};
  x[50] = t<T>(100.0);
  f.apply(x);
  for (std::size_t i = 0; i < 50; ++i)
    EXPECT_NEAR(d(x[50 - i]), d(x[50 + i]), tol<T>(100) * 4) << i;  // zero phase
  double sum = 0;
  for (auto v : x) sum += d(v);
  EXPECT_NEAR(sum, 100.0, 0.01 * 100.0);  // unit DC gain
  // a constant record passes unchanged (steady-state start), an alternating one is removed
  std::array<T, 64> c{}, alt{};
  for (std::size_t i = 0; i < 64; ++i) {
    c[i] = t<T>(3.0);
    alt[i] = t<T>(i % 2 ? 10.0 : -10.0);
  }
  f.apply(c);
  f.apply(alt);
  for (std::size_t i = 0; i < 64; ++i) EXPECT_NEAR(d(c[i]), 3.0, tol<T>(3) * 4);
  for (std::size_t i = 16; i < 48; ++i) EXPECT_LT(std::fabs(d(alt[i])), 0.05);
}

TYPED_TEST(Paper1Blocks, IlcUpdateByHand) {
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

TYPED_TEST(Paper1Blocks, IlcPeriodicWraps) {
  using T = TypeParam;
  ptp::Ilc<T, 4, 1> ilc;
  ASSERT_EQ(ilc.set_params({.k = 1.0, .tau_samples = 1, .sample_rate_hz = 1000.0, .periodic = true}),
            ptp::Status::ok);
  for (double e : {1.0, 2.0, 3.0, 4.0}) (void)ilc.step(t<T>(e));
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
  const double want[] = {2, 3, 4, 1};  // e(t + 1) with the ring wrapping to the start
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(d(ilc.feedforward(i)), want[i], tol<T>());
}

TYPED_TEST(Paper1Blocks, OnePoleTail) {
  using T = TypeParam;
  ptp::OnePoleTail<T> tail;
  EXPECT_EQ(tail.set_params({.pole = 1.0, .gain = 1.0}), ptp::Status::invalid_parameter);
  ASSERT_EQ(tail.set_params({.pole = 0.5, .gain = 2.0}), ptp::Status::ok);
  EXPECT_NEAR(d(tail.step_increment(t<T>(4.0))), 2.0 * 2.0, tol<T>(4));  // q = 0.5 * 4
  EXPECT_NEAR(d(tail.step_increment(T{})), 2.0 * 1.0, tol<T>(4));        // q = 0.5 * 2
  EXPECT_NEAR(d(tail.step_increment(T{})), 2.0 * 0.5, tol<T>(4));
  tail.reset();
  EXPECT_EQ(tail.state(), T{});
}

TYPED_TEST(Paper1Blocks, ComposedLoopSumsBlocksAndAllocatesNothing) {
  using T = TypeParam;
  using Q = ptp::LookaheadQueue<T, 3, 2>;
  ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::Fir<T, 3, 2>, ptp::SlidingMode<T>> loop;
  ASSERT_EQ(loop.template block<0>().set_params({.kp = 2.0}), ptp::Status::ok);
  ASSERT_EQ(loop.template block<1>().set_params({.w = {0, 0, 1.0, 0, 0}}),
            ptp::Status::ok);  // v_fir = x_r(k)
  ASSERT_EQ(loop.template block<2>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 16.0}),
            ptp::Status::ok);
  Q q;
  q.prime(t<T>(10.0));
  // e = 10 - 6 = 4: P 8, FIR 10, SMC 16 * 4/8 = 8
  EXPECT_NEAR(d(loop.step(q, t<T>(6.0))), 26.0, tol<T>(26));
  // each block's share, logged without recomputing it
  EXPECT_NEAR(d(loop.template block<0>().output()), 8.0, tol<T>());
  EXPECT_NEAR(d(loop.template block<1>().output()), 10.0, tol<T>());
  EXPECT_NEAR(d(loop.template block<2>().output()), 8.0, tol<T>(8));
  EXPECT_EQ(loop.output(), loop.template block<0>().output() + loop.template block<1>().output() +
                               loop.template block<2>().output());
  ptp::PositionLoop<T, ptp::LookaheadQueue<T, 1, 0>, ptp::PControl<T>, ptp::Ilc<T, 64, 2>> ilc_loop;
  ASSERT_EQ(ilc_loop.template block<0>().set_params({.kp = 1.0}), ptp::Status::ok);
  ASSERT_EQ(ilc_loop.template block<1>().set_params(
                {.k = 0.5, .tau_samples = 3, .cutoff_hz = 100.0, .sample_rate_hz = 1000.0}),
            ptp::Status::ok);
  ptp::LookaheadQueue<T, 1, 0> q1;
  using Q11 = ptp::LookaheadQueue<T, 11, 8>;
  ptp::PositionLoop<T, Q11, ptp::PControl<T>, ptp::FirIncrement<T, 10, 8>, ptp::OnePoleTail<T>,
                    ptp::SlidingMode<T>>
      ours;
  ASSERT_EQ(ours.template block<0>().set_params({.kp = 1.0}), ptp::Status::ok);
  ASSERT_EQ(ours.template block<2>().set_params({.pole = 0.95, .gain = 1.0}), ptp::Status::ok);
  ASSERT_EQ(ours.template block<3>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0}),
            ptp::Status::ok);
  Q11 q11;
  const auto n = ptp::test::count_allocations([&] {
    for (int k = 0; k < 100; ++k) {
      q11.push(t<T>(k));
      (void)ours.step(q11, t<T>(k - 1));
    }
    ours.reset();
    for (int k = 0; k < 100; ++k) {
      q.push(t<T>(k));
      (void)loop.step(q, t<T>(k - 1));
      q1.push(t<T>(k));
      (void)ilc_loop.step(q1, t<T>(k - 1));
    }
    (void)ilc_loop.template block<1>().end_cycle();
    loop.reset();
    ilc_loop.reset();
  });
  EXPECT_EQ(n, 0u);
}

// ---------------------------------------------------------------------------------------------
// ILC on a simple plant: x(k+1) = x(k) + T u(k - 1) (an integrator behind a one-sample delay).
// With P feedback Kp and look-ahead tau the error energy falls every cycle when eq. 9 holds
// over the band, and grows when it is violated.
std::vector<double> ilc_energy(double kp, double k, std::size_t tau, double cutoff, int cycles) {
  constexpr std::size_t N = 200;
  ptp::Ilc<double, N, 2> ilc;
  EXPECT_EQ(ilc.set_params({.k = k,
                            .tau_samples = static_cast<std::uint32_t>(tau),
                            .cutoff_hz = cutoff,
                            .sample_rate_hz = 1000.0}),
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

}  // namespace
