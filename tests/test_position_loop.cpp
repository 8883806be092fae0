// SPDX-License-Identifier: MIT
// PositionLoop: against hand-computed values, for float, double and Q15.16.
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
class PositionLoopTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(PositionLoopTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(PositionLoopTest, ComposedLoopSumsBlocksAndAllocatesNothing) {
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
}  // namespace
