// SPDX-License-Identifier: MIT
// PositionLoop: against hand-computed values, for float, double and Q15.16.
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/sensor_guard.hpp>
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
class PositionLoopTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(PositionLoopTest, Types);

using ptp::test::d;
using ptp::test::pos;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(PositionLoopTest, ComposedLoopSumsBlocksAndAllocatesNothing) {
  using T = TypeParam;
  using Q = ptp::LookaheadQueue<T, 3, 2>;
  ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::Fir<T, 3, 2>, ptp::SlidingMode<T>> loop;
  ASSERT_EQ(loop.template block<0>().set_params({.kp = 2.0}), ptp::Status::ok);
  ASSERT_EQ(loop.template block<1>().set_params({.w = {0, 0, -1.0, 0, 1.0}}),
            ptp::Status::ok);  // v_fir = x_r(k + 2) - x_r(k)
  ASSERT_EQ(loop.template block<2>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 16.0}),
            ptp::Status::ok);
  Q q;
  q.prime(pos(10.0));
  (void)q.push(pos(12.0));
  (void)q.push(pos(15.0));  // x_r(k) = 10, x_r(k + 2) = 15
  // e = 10 - 6 = 4: P 8, FIR 5, SMC 16 * 4/8 = 8
  EXPECT_NEAR(d(loop.step(q, pos(6.0))), 21.0, tol<T>(26));
  // each block's share, logged without recomputing it
  EXPECT_NEAR(d(loop.template block<0>().output()), 8.0, tol<T>());
  EXPECT_NEAR(d(loop.template block<1>().output()), 5.0, tol<T>());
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
      (void)q11.push(pos(k));
      (void)ours.step(q11, pos(k - 1));
    }
    ours.reset();
    for (int k = 0; k < 100; ++k) {
      (void)q.push(pos(k));
      (void)loop.step(q, pos(k - 1));
      (void)q1.push(pos(k));
      (void)ilc_loop.step(q1, pos(k - 1));
    }
    (void)ilc_loop.template block<1>().end_cycle();
    loop.reset();
    ilc_loop.reset();
  });
  EXPECT_EQ(n, 0u);
}

// An error T cannot hold (Q15.16: beyond 32768 counts) saturates, and says so: the error hook, the
// loop's counter, and step_guarded's status; the step still commands in the error's direction.
ptp::ErrorInfo g_heard{};
void hear(const ptp::ErrorInfo& e) noexcept { g_heard = e; }
TEST(PositionLoopFixed, AnErrorBeyondTheScalarIsReported) {
  using Q = ptp::LookaheadQueue<Q16, 1, 0>;
  ptp::PositionLoop<Q16, Q, ptp::PControl<Q16>> loop;
  ASSERT_EQ(loop.block<0>().set_params({.kp = 0.5}), ptp::Status::ok);
  Q q;
  q.prime(pos(100000.0));
  ptp::set_error_hook(hear);
  const Q16 u = loop.step(q, pos(0.0));
  ptp::set_error_hook(nullptr);
  EXPECT_EQ(loop.saturations(), 1u);
  EXPECT_EQ(g_heard.status, ptp::Status::out_of_range);
  EXPECT_STREQ(g_heard.where, "PositionLoop::step");
  EXPECT_GT(ptp::to_double(u), 16000.0);  // Kp times the saturated error, towards the reference
  ptp::SensorGuard guard;
  ptp::Status st = ptp::Status::ok;
  (void)loop.step_guarded(q, pos(0.0), guard, &st);
  EXPECT_EQ(st, ptp::Status::out_of_range);
  (void)loop.step_guarded(q, pos(99000.0), guard, &st);
  EXPECT_EQ(st, ptp::Status::ok);
  EXPECT_EQ(loop.saturations(), 2u);
}

// A sensor fault: no block steps, the safe command goes out, and the next good sample resyncs.
TYPED_TEST(PositionLoopTest, GuardedStepRefusesBadReadings) {
  using T = TypeParam;
  using Q = ptp::LookaheadQueue<T, 2, 0>;
  ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::SlidingMode<T>> loop;
  ASSERT_EQ(loop.template block<0>().set_params({.kp = 1.0}), ptp::Status::ok);
  ASSERT_EQ(loop.template block<1>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 8.0}),
            ptp::Status::ok);
  ptp::SensorGuard guard;
  ASSERT_EQ(guard.set_params({.max_jump_counts = 10.0}), ptp::Status::ok);
  Q q;
  q.prime(pos(4e9));  // beyond int32: the count wraps, nothing else changes
  ptp::Status st = ptp::Status::ok;
  EXPECT_NEAR(d(loop.step_guarded(q, pos(4e9 - 2.0), guard, &st)), 2.0 + 2.0, tol<T>(4));
  EXPECT_EQ(st, ptp::Status::ok);
  EXPECT_EQ(loop.step_guarded(q, pos(4e9 - 500.0), guard, &st, t<T>(0.25)), t<T>(0.25));  // a jump
  EXPECT_EQ(st, ptp::Status::sensor_fault);
  EXPECT_EQ(loop.step_guarded(q, pos(4e9 - 3.0), guard, &st, t<T>(0.25), T{}, false), t<T>(0.25));
  EXPECT_EQ(st, ptp::Status::sensor_fault);  // the sensor flagged it
  // resynced: the SMC's difference restarts (de = 0), e = 3
  EXPECT_NEAR(d(loop.step_guarded(q, pos(4e9 - 3.0), guard, &st)), 3.0 + 3.0, tol<T>(6));
  EXPECT_EQ(st, ptp::Status::ok);
}

}  // namespace
