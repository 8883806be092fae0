// SPDX-License-Identifier: MIT
// NctfController: tests for float, double and Q15.16.
#include <ptp/design/nctf_design.hpp>
#include <ptp/paper2/conditional_notch.hpp>
#include <ptp/paper2/nct_table.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pi_freeze.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "paper2_fixtures.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
template <class T>
class NctfControllerTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(NctfControllerTest, Types);

using ptp::test::d;
using ptp::test::t;
template <class T>
double tol(double scale = 1.0) {
  return ptp::test::tol<T>(scale, 8.0);
}

using ptp::test::small_nct;
// A notch at 5 kHz, active at rest within 10 of the target.
ptp::ConditionalNotchParams micro_notch(double freq_hz, double zeta) {
  return {.freq_hz = freq_hz,
          .zeta = zeta,
          .sample_rate_hz = 5000.0,
          .d_micro = 10.0,
          .hysteresis = 0.5,
          .require_rest = true,
          .rest_rate = 0.5,
          .fade_samples = 16,
          .dwell_samples = 3};
}

TYPED_TEST(NctfControllerTest, NctfVariantsAndComposition) {
  using T = TypeParam;
  ptp::NctfControllerParams<5> p;
  p.nct = small_nct();
  p.pi = {.kp = 2.0, .ki_per_s = 0.0, .output_limit = 100.0, .sample_rate_hz = 5000.0};
  ptp::NctfController<T, 5, ptp::nctf::ContinuousMotion> cm;
  ptp::NctfController<T, 5, ptp::nctf::Conventional> cv;
  auto bad = p;
  bad.pi.output_limit = -1;
  EXPECT_EQ(cm.set_params(bad), ptp::Status::invalid_parameter);
  EXPECT_FALSE(cm.ready());
  ASSERT_EQ(cm.set_params(p), ptp::Status::ok);
  ASSERT_EQ(cv.set_params(p), ptp::Status::ok);
  // e = 3 -> NCT rate -1.25; velocity 0.5: conventional u_p = -0.5 + 1.25 = 0.75 -> u = 1.5
  EXPECT_NEAR(d(cv.step(t<T>(3.0), t<T>(0.4), t<T>(0.5))), 1.5, tol<T>(2));
  // CM adds the reference rate: u_p = 0.4 - 0.5 + 1.25 = 1.15 -> 2.3
  EXPECT_NEAR(d(cm.step(t<T>(3.0), t<T>(0.4), t<T>(0.5))), 2.3, tol<T>(2));
  // with the reference at rest they are the same law (paper: identical for PTP positioning)
  EXPECT_NEAR(d(cm.step(t<T>(3.0), T{}, t<T>(0.5))), d(cv.step(t<T>(3.0), T{}, t<T>(0.5))), tol<T>());
  auto pn = p;
  pn.use_notch = true;
  pn.notch = micro_notch(255, 1.0);
  ptp::NctfController<T, 5, ptp::nctf::ContinuousMotion> with_notch;
  ASSERT_EQ(with_notch.set_params(pn), ptp::Status::ok);
  ptp::PidAntiWindup<T> pid;
  ASSERT_EQ(
      pid.set_params({.kp = 1.0, .ki_per_s = 0.1, .kd = 0.1, .output_limit = 5.0, .sample_rate_hz = 10.0}),
      ptp::Status::ok);
  const auto n = ptp::test::count_allocations([&] {
    for (int k = 0; k < 1000; ++k) {
      (void)cm.step(t<T>(k * 0.01 - k * 0.009), t<T>(0.1), t<T>(0.09));
      (void)with_notch.step(t<T>(0.001 * (k % 7)), T{}, T{});
      (void)pid.step(t<T>(0.01 * (k % 5)), t<T>(0.1));
    }
    cm.reset();
    with_notch.reset();
    pid.reset();
  });
  EXPECT_EQ(n, 0u);
}

// An active notch filters the PI's saturated output, and a filter overshoots: the command is
// that filter's output saturated to the PI's limit, never beyond it. A twin notch fed the same PI
// outputs shows the overshoot the saturation removes (its state is the controller's notch's).
TYPED_TEST(NctfControllerTest, AnActiveNotchNeverCommandsPastThePiLimit) {
  using T = TypeParam;
  ptp::NctfControllerParams<5> p;
  p.nct = small_nct();
  p.pi = {.kp = 50.0, .ki_per_s = 0.0, .output_limit = 2.0, .sample_rate_hz = 5000.0};
  p.use_notch = true;
  p.notch = micro_notch(300, 0.3);
  ptp::NctfController<T, 5, ptp::nctf::ContinuousMotion> cm;
  ASSERT_EQ(cm.set_params(p), ptp::Status::ok);
  ptp::ConditionalNotch<T> twin;
  ASSERT_EQ(twin.set_params(p.notch), ptp::Status::ok);
  const T limit = t<T>(p.pi.output_limit);
  int over = 0, active = 0, fading = 0;
  for (int k = 0; k < 2000; ++k) {
    // at rest within the micro range, then out of it (the fade); the velocity a square wave
    // that drives the PI from one limit to the other
    const T e = t<T>(k < 1500 ? 0.5 : 20.0);
    const T v = t<T>((k / 40) % 2 == 0 ? 1.0 : -1.0);
    const T u = cm.step(e, T{}, v);
    const T unbounded = twin.step(cm.pi().output(), e, T{});
    ASSERT_EQ(u, ptp::saturate(unbounded, limit)) << "sample " << k;
    ASSERT_LE(std::abs(d(u)), p.pi.output_limit) << "sample " << k;
    over += std::abs(d(unbounded)) > p.pi.output_limit ? 1 : 0;
    active += cm.notch().active() ? 1 : 0;
    fading += cm.notch().fading() ? 1 : 0;
  }
  EXPECT_GT(active, 1000);
  EXPECT_GT(fading, 5);
  EXPECT_GT(over, 50) << "the unsaturated notch must overshoot (or the test would see nothing)";
}

// A NaN velocity makes the NCT deviation NaN, and the PI takes a NaN input as absent
// (safe_input: NaN -> 0): the command is the integral part and the integrator does not move.
// Inf and absurd values are clamped; no input takes the command beyond the output limit.
template <class T>
class NctfFloatTest : public ::testing::Test {};
using FloatTypes = ::testing::Types<double, float>;
TYPED_TEST_SUITE(NctfFloatTest, FloatTypes);

TYPED_TEST(NctfFloatTest, ANonFiniteVelocityHoldsTheIntegralAndNoInputPassesTheLimit) {
  using T = TypeParam;
  ptp::NctfControllerParams<5> p;
  p.nct = small_nct();
  p.pi = {.kp = 2.0, .ki_per_s = 50.0, .output_limit = 5.0, .sample_rate_hz = 5000.0};
  ptp::NctfController<T, 5, ptp::nctf::ContinuousMotion> cm;
  ASSERT_EQ(cm.set_params(p), ptp::Status::ok);
  for (int k = 0; k < 20; ++k) (void)cm.step(T(3), T(0.1), T(0.2));
  const T held = cm.pi().integral();
  const T ui = cm.pi().integral_output();
  ASSERT_NE(ui, T{});
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  EXPECT_EQ(cm.step(T(3), T(0.1), nan), ui);     // the PI's integral part: as if the deviation were 0
  EXPECT_EQ(cm.pi().integral(), held);           // the integrator holds
  EXPECT_EQ(cm.step(T(3), T(0.1), inf), T(-5));  // an infinite velocity: clamped, then saturated
  EXPECT_EQ(cm.step(T(3), T(0.1), -inf), T(5));
  EXPECT_TRUE(std::isfinite(static_cast<double>(cm.pi().integral())));

  ptp::PidAntiWindup<T> pid, twin;
  const ptp::PidAntiWindupParams pp{
      .kp = 2.0, .ki_per_s = 1.0, .kd = 0.5, .output_limit = 10.0, .sample_rate_hz = 10.0};
  ASSERT_EQ(pid.set_params(pp), ptp::Status::ok);
  ASSERT_EQ(twin.set_params(pp), ptp::Status::ok);
  for (int k = 0; k < 5; ++k) {
    // a NaN velocity: the D term drops out, the same command as with velocity 0
    EXPECT_EQ(pid.step(T(1.5), nan), twin.step(T(1.5), T{}));
    EXPECT_EQ(pid.integral(), twin.integral());
  }

  // anything at all: the command stays finite and within the limit of the PI
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const std::array<T, 7> odd{nan, inf, -inf, T(1e30), T(-1e30), std::numeric_limits<T>::max(), T{}};
  for (int k = 0; k < 20000; ++k) {
    const auto pick = [&](double scale) {
      return k % 3 == 0 ? odd[static_cast<std::size_t>(rng() % odd.size())] : T(scale * uni(rng));
    };
    const T u = cm.step(pick(1e3), pick(10.0), pick(10.0));
    ASSERT_TRUE(std::abs(static_cast<double>(u)) <= 5.0) << k << " " << u;
    const T v = pid.step(pick(1e3), pick(10.0));
    ASSERT_TRUE(std::abs(static_cast<double>(v)) <= 10.0) << k << " " << v;
  }
  EXPECT_TRUE(std::isfinite(static_cast<double>(cm.pi().integral())));
  EXPECT_TRUE(std::isfinite(static_cast<double>(pid.integral())));
}

// ---------------------------------------------------------------------------------------------
// Design procedure helpers on synthetic data with known answers
}  // namespace
