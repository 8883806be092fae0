// SPDX-License-Identifier: MIT
// ConditionalNotch: tests for float, double and Q15.16.
#include <ptp/design/nctf_design.hpp>
#include <ptp/paper2/conditional_notch.hpp>
#include <ptp/paper2/nct_table.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pi_freeze.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
template <class T>
class ConditionalNotchTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(ConditionalNotchTest, Types);

using ptp::test::d;
using ptp::test::t;
template <class T>
double tol(double scale = 1.0) {
  return ptp::test::tol<T>(scale, 8.0);
}

TYPED_TEST(ConditionalNotchTest, NotchFrequencyResponse) {
  using T = TypeParam;
  const double fs = 5000, fn = 255, zeta = 1.0;
  ptp::ConditionalNotch<T> n;
  ASSERT_EQ(n.set_params({.freq_hz = fn,
                          .zeta = zeta,
                          .sample_rate_hz = fs,
                          .d_micro = 1e4,
                          .hysteresis = 0.0,
                          .require_rest = false,
                          .rest_rate = 0.0,
                          .fade_samples = 0,
                          .dwell_samples = 0}),
            ptp::Status::ok);  // always on
  const auto gain = [&](double f) {
    n.reset();
    double s = 0, c = 0;
    const int N = static_cast<int>(fs);  // 1 s, then 1 s measured
    for (int k = 0; k < 2 * N; ++k) {
      const double w = 2 * 3.141592653589793 * f * k / fs;
      const double y = d(n.step(t<T>(100.0 * std::sin(w)), T{}, T{}));
      if (k >= N) {
        s += y * std::sin(w);
        c += y * std::cos(w);
      }
    }
    return 2 * std::hypot(s, c) / N / 100.0;
  };
  EXPECT_LT(gain(fn), 0.01);  // the notch lands on w_notch (pre-warped)
  for (double f : {5.0, 30.0, 1500.0}) {
    const std::complex<double> s(0, 2 * 3.141592653589793 * f), w(2 * 3.141592653589793 * fn, 0);
    const double eq6 = std::abs((s * s + w * w) / (s * s + 2 * zeta * w * s + w * w));
    EXPECT_NEAR(gain(f), eq6, f < 100 ? 0.01 : 0.1) << f;  // Tustin warps high frequencies a little
  }
  EXPECT_NEAR(gain(5.0), 1.0, 0.01);  // unity far below
  EXPECT_EQ(n.set_params({.freq_hz = 3000,
                          .zeta = 1,
                          .sample_rate_hz = fs,
                          .d_micro = 1,
                          .hysteresis = 0,
                          .require_rest = false,
                          .rest_rate = 0,
                          .fade_samples = 0,
                          .dwell_samples = 0}),
            ptp::Status::inconsistent);  // above Nyquist
}

TYPED_TEST(ConditionalNotchTest, NotchSwitchesBumplesslyWithHysteresisRestGateAndDwell) {
  using T = TypeParam;
  ptp::ConditionalNotch<T> n;
  ASSERT_EQ(n.set_params({.freq_hz = 255,
                          .zeta = 1.0,
                          .sample_rate_hz = 5000,
                          .d_micro = 1.0,
                          .hysteresis = 0.5,
                          .require_rest = true,
                          .rest_rate = 0.01,
                          .fade_samples = 16,
                          .dwell_samples = 5}),
            ptp::Status::ok);
  // a command with a 255 Hz ripple on a constant level
  const auto cmd = [](int k) { return 2.0 + 0.3 * std::sin(2 * 3.141592653589793 * 255 * k / 5000.0); };
  double prev = cmd(0), worst_jump = 0, ripple_jump = 0;
  int k = 0;
  bool seen_on = false, seen_off = false;
  const auto run = [&](double e, double ref_rate, int samples) {
    for (int i = 0; i < samples; ++i, ++k) {
      const bool was = n.active();
      const double y = d(n.step(t<T>(cmd(k)), t<T>(e), t<T>(ref_rate)));
      const double jump = std::fabs(y - prev);
      ripple_jump = std::max(ripple_jump, std::fabs(cmd(k) - cmd(k - 1)));
      if (was != n.active()) {
        worst_jump = std::max(worst_jump, jump);
        (n.active() ? seen_on : seen_off) = true;
      }
      prev = y;
    }
  };
  run(5.0, 0.0, 200);  // outside d_micro: off
  EXPECT_FALSE(n.active());
  run(0.5, 0.0, 3);  // inside, but the dwell (5 samples) has not passed
  EXPECT_FALSE(n.active());
  run(0.5, 0.0, 400);  // on
  EXPECT_TRUE(n.active());
  run(1.3, 0.0, 50);  // inside the hysteresis band (off only above 1.5): stays on
  EXPECT_TRUE(n.active());
  run(0.5, 0.5, 1);  // the reference moves: off (fading)
  EXPECT_FALSE(n.active());
  run(0.5, 0.5, 100);
  run(0.5, 0.0, 400);
  run(2.0, 0.0, 100);  // outside: off
  EXPECT_FALSE(n.active());
  EXPECT_TRUE(seen_on);
  EXPECT_TRUE(seen_off);
  // no kick: a switch moves the output no more than the command itself moves per sample
  EXPECT_LE(worst_jump, ripple_jump + 0.05);
}

}  // namespace
