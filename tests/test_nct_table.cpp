// SPDX-License-Identifier: MIT
// NctTable: tests for float, double and Q15.16.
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
#include "paper2_fixtures.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
template <class T>
class NctTableTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(NctTableTest, Types);

using ptp::test::d;
using ptp::test::t;
template <class T>
double tol(double scale = 1.0) {
  return ptp::test::tol<T>(scale, 8.0);
}

using ptp::test::small_nct;

TYPED_TEST(NctTableTest, NctLookupInterpolatesSymmetricallyAndSaturates) {
  using T = TypeParam;
  ptp::NctTable<T, 5> nct;
  EXPECT_FALSE(nct.ready());
  auto bad = small_nct();
  bad.rate[2] = 0.5;  // not monotone
  EXPECT_EQ(nct.set_params(bad), ptp::Status::invalid_parameter);
  bad = small_nct();
  bad.rate[0] = 0.1;  // must pass through the origin
  EXPECT_EQ(nct.set_params(bad), ptp::Status::invalid_parameter);
  bad = small_nct();
  bad.spacing = 0;
  EXPECT_EQ(nct.set_params(bad), ptp::Status::invalid_parameter);
  EXPECT_FALSE(nct.ready());
  ASSERT_EQ(nct.set_params(small_nct()), ptp::Status::ok);
  EXPECT_NEAR(d(nct.rate(t<T>(1.0))), -0.5, tol<T>());    // linear part: slope -alpha
  EXPECT_NEAR(d(nct.rate(t<T>(3.0))), -1.25, tol<T>());   // between 1.0 and 1.5
  EXPECT_NEAR(d(nct.rate(t<T>(-3.0))), 1.25, tol<T>());   // odd symmetry
  EXPECT_NEAR(d(nct.rate(t<T>(8.0))), -2.0, tol<T>());    // last point
  EXPECT_NEAR(d(nct.rate(t<T>(500.0))), -2.0, tol<T>());  // beyond: holds the top speed
  EXPECT_EQ(d(nct.rate(T{})), 0.0);
  // monotone: |rate| never decreases with |e|
  double prev = 0;
  for (double e = 0; e < 12; e += 0.01) {
    const double r = -d(nct.rate(t<T>(e)));
    EXPECT_GE(r + tol<T>(), prev) << e;
    EXPECT_NEAR(d(nct.rate(t<T>(-e))), r, tol<T>());
    prev = r;
  }
}

}  // namespace
