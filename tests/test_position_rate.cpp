// SPDX-License-Identifier: MIT
// PositionRate: the velocity from a sensor's counts, formed in integers: the same at the origin
// and across the wrap, for float, double and Q15.16; a difference T cannot hold is reported.
#include <ptp/axis/position_rate.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class PositionRateTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(PositionRateTest, Types);

TYPED_TEST(PositionRateTest, TheDifferenceTimesTheRatePerCount) {
  using T = TypeParam;
  // paper 2's motor encoder: lead / 2^20 = 0.0019 um per count, 0.2 ms per sample -> um/ms
  const double per_count = 2000.0 / 1048576.0 / 0.2;
  const auto run = [&](double base) {
    ptp::PositionRate<T> v;
    EXPECT_EQ(v.set_params({.rate_per_count = per_count}), ptp::Status::ok);
    std::vector<T> out;
    const ptp::Position o = ptp::test::pos(base);
    for (int k = 0; k < 50; ++k) out.push_back(v.step(o + ptp::Displacement::from_counts(37 * k * k)));
    EXPECT_EQ(out[0], T{});  // the first sample: no difference yet
    EXPECT_NEAR(ptp::to_double(out[10]), 37.0 * 19 * per_count, 1e-3);
    return out;
  };
  const auto here = run(0.0);
  EXPECT_EQ(here, run(2147483648.0 - 5000.0));  // across the int32 wrap of the count
  EXPECT_EQ(here, run(-7e11));
}

TEST(PositionRate, ADifferenceBeyondTheScalarIsReported) {
  ptp::PositionRate<Q16, ptp::Units::counts> v;  // counts per sample in Q15.16: +-32768
  ASSERT_EQ(v.set_params({.rate_per_count = 1.0}), ptp::Status::ok);
  EXPECT_EQ(v.set_params({.rate_per_count = 2.0}), ptp::Status::invalid_parameter);  // Units::counts: 1
  (void)v.step(ptp::test::pos(0.0));
  EXPECT_EQ(v.step(ptp::test::pos(100000.0)), Q16::max());
  EXPECT_EQ(v.saturations(), 1u);
  v.reset();
  EXPECT_EQ(v.step(ptp::test::pos(5.0)), Q16{});  // reset: the next difference is zero
}

}  // namespace
