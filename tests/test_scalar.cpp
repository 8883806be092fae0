// SPDX-License-Identifier: MIT
#include <ptp/scalar.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class ScalarTraits : public ::testing::Test {};
using Types = ::testing::Types<float, double, Q16, ptp::q15, ptp::q31>;
TYPED_TEST_SUITE(ScalarTraits, Types);

static_assert(ptp::Scalar<float> && ptp::Scalar<double> && ptp::Scalar<Q16> && ptp::Scalar<ptp::q15>);
static_assert(!ptp::Scalar<int>, "plain integers are not ptp scalars (no defined scaling)");

TYPED_TEST(ScalarTraits, HelpersBehaveAlike) {
  using T = TypeParam;
  const T a = ptp::from_double<T>(0.25), b = ptp::from_double<T>(-0.5);
  EXPECT_NEAR(ptp::to_double(a), 0.25, 1e-9);
  EXPECT_EQ(ptp::abs(b), ptp::from_double<T>(0.5));
  EXPECT_EQ(ptp::min(a, b), b);
  EXPECT_EQ(ptp::max(a, b), a);
  EXPECT_EQ(ptp::clamp(ptp::from_double<T>(0.9), b, a), a);
  EXPECT_EQ(ptp::clamp(ptp::from_double<T>(-0.9), b, a), b);
  EXPECT_EQ(ptp::saturate(ptp::from_double<T>(-0.9), a), -a);
  EXPECT_EQ(ptp::sat_unit(ptp::from_double<T>(0.3)), ptp::from_double<T>(0.3));
  EXPECT_TRUE(ptp::is_finite(a));
  EXPECT_EQ(ptp::zero<T>(), ptp::from_double<T>(0.0));
  // Accumulator: sum of products, then one conversion
  ptp::Accumulator<T> acc;
  acc.mac(a, b);
  acc.mac(a, a);
  EXPECT_NEAR(ptp::to_double(acc.value()), -0.125 + 0.0625, 1e-6);
}

TEST(ScalarTraitsFloat, NonFiniteDetectedAndClampedSafely) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ptp::is_finite(nan));
  EXPECT_FALSE(ptp::is_finite(inf));
  EXPECT_FALSE(ptp::is_finite(-inf));
  EXPECT_FALSE(ptp::is_finite(static_cast<float>(inf)));
  EXPECT_EQ(ptp::clamp(nan, -1.0, 1.0), -1.0);  // NaN cannot slip through a limit
  EXPECT_EQ(ptp::from_double<float>(1e300), std::numeric_limits<float>::max());
  EXPECT_EQ(ptp::from_double<float>(-1e300), std::numeric_limits<float>::lowest());
}

TEST(ScalarTraitsFixed, OneOfPureFractionSaturates) {
  EXPECT_EQ(ptp::one<ptp::q15>(), ptp::q15::max());
  EXPECT_EQ(ptp::one<Q16>().raw(), 65536);
  EXPECT_EQ(ptp::abs(ptp::q15::min()), ptp::q15::max());
}

}  // namespace
