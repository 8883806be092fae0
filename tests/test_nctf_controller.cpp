// SPDX-License-Identifier: MIT
// NctfController: tests for float, double and Q15.16.
#include <ptp/conditional_notch.hpp>
#include <ptp/design/nctf_design.hpp>
#include <ptp/nct_table.hpp>
#include <ptp/nctf_controller.hpp>
#include <ptp/pi_freeze.hpp>
#include <ptp/pid_anti_windup.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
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
  pn.notch = {.freq_hz = 255,
              .zeta = 1.0,
              .sample_rate_hz = p.pi.sample_rate_hz,
              .d_micro = 10.0,
              .hysteresis = 0.5,
              .require_rest = true,
              .rest_rate = 0.5,
              .fade_samples = 16,
              .dwell_samples = 3};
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

// ---------------------------------------------------------------------------------------------
// Design procedure helpers on synthetic data with known answers
}  // namespace
