// SPDX-License-Identifier: MIT
// LookaheadQueue: increments, positions and errors against hand-computed values, for float,
// double and Q15.16; the same numbers at any place of the travel; saturation reported.
#include <ptp/loop/lookahead_queue.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class LookaheadQueueTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(LookaheadQueueTest, Types);

using ptp::test::d;
using ptp::test::pos;
using ptp::test::t;

TYPED_TEST(LookaheadQueueTest, IncrementsPositionsAndHold) {
  using T = TypeParam;
  ptp::LookaheadQueue<T, 3, 2> q;  // x_r(k-2) ... x_r(k+2): increments d(k-1) ... d(k+2)
  static_assert(decltype(q)::increment_count == 4);
  q.prime(pos(5.0));
  for (int j = -1; j <= 2; ++j) EXPECT_EQ(q.increment(j), T{});
  for (int i = 1; i <= 4; ++i) q.push(pos(10.0 * i));
  // positions oldest first: 5, 10, 20, 30, 40 -> x_r(k) = 20; increments 5, 10, 10, 10
  EXPECT_EQ(q.current(), pos(20.0));
  EXPECT_EQ(q.position(2), pos(40.0));
  EXPECT_EQ(q.position(9), pos(40.0));  // clamps to the newest
  EXPECT_EQ(q.increment(-1), t<T>(5.0));
  EXPECT_EQ(q.increment(0), t<T>(10.0));
  EXPECT_EQ(q.increment(2), t<T>(10.0));
  EXPECT_EQ(q.increment(7), t<T>(10.0));  // clamps to the window
  EXPECT_EQ(q.increment(-9), t<T>(5.0));
  EXPECT_EQ(q.increments()[0], t<T>(5.0));  // contiguous, oldest first
  bool sat = false;
  EXPECT_EQ(q.error(pos(17.5), sat), t<T>(2.5));
  EXPECT_FALSE(sat);
  for (int i = 0; i < 5; ++i) q.hold();  // past the trajectory's end: holds the final value
  for (int j = -1; j <= 2; ++j) EXPECT_EQ(q.increment(j), T{});
  EXPECT_EQ(q.current(), pos(40.0));
}

// What the blocks read is formed in integers: a reference 1.5e9 counts away, and one across the
// 2^31 wrap of the count, give the same increments and errors bit for bit.
TYPED_TEST(LookaheadQueueTest, TheSameNumbersAtAnyPlaceOfTheTravel) {
  using T = TypeParam;
  const auto run = [](double offset) {
    ptp::LookaheadQueue<T, 4, 3> q;
    const ptp::Position o = pos(offset);  // an integer count: the positions are o + rel exactly
    q.prime(o);
    std::vector<T> seen;
    for (int k = 1; k <= 40; ++k) {
      const double rel = 0.37 * k * k - 0.125 * k;  // fractions of a count
      EXPECT_EQ(q.push(o + ptp::Displacement::from_double(rel)), ptp::Status::ok);
      bool sat = false;
      seen.push_back(q.error(o + ptp::Displacement::from_double(std::floor(rel / 2)), sat));
      for (int j = -2; j <= 3; ++j) seen.push_back(q.increment(j));
      EXPECT_FALSE(sat);
    }
    return seen;
  };
  const auto at_origin = run(0.0);
  for (double offset : {1.5e9, -1.5e9, 2147483648.0 - 100.0, 4294967296.0 * 3 + 12345.0}) {
    const auto there = run(offset);
    ASSERT_EQ(there.size(), at_origin.size());
    for (std::size_t i = 0; i < there.size(); ++i) ASSERT_EQ(there[i], at_origin[i]) << offset << " " << i;
  }
}

TYPED_TEST(LookaheadQueueTest, ScaledUnits) {
  using T = TypeParam;
  ptp::LookaheadQueue<T, 2, 0, ptp::Units::scaled> q;
  ASSERT_EQ(q.set_params({.units_per_count = 0.00124}), ptp::Status::ok);  // um per 1.24 nm count
  q.prime(pos(1e9));
  (void)q.push(pos(1e9 + 1000.5));
  EXPECT_NEAR(d(q.increment(0)), 1.24062, 1e-4);
  bool sat = false;
  EXPECT_NEAR(d(q.error(pos(1e9 - 2000.0), sat)), 3.72062, 1e-4);
  // Units::counts takes only 1
  ptp::LookaheadQueue<T, 2, 0> c;
  EXPECT_EQ(c.set_params({.units_per_count = 2.0}), ptp::Status::invalid_parameter);
  EXPECT_EQ(c.set_params({.units_per_count = 1.0}), ptp::Status::ok);
  EXPECT_EQ(q.set_params({.units_per_count = -1.0}), ptp::Status::invalid_parameter);
}

// Q15.16 holds +-32768 units: an increment or an error beyond that saturates and is reported
// (the status, the counter), never silently.
TEST(LookaheadQueueFixed, SaturationIsReported) {
  ptp::LookaheadQueue<Q16, 2, 1> q;
  q.prime(pos(0.0));
  EXPECT_EQ(q.push(pos(40000.0)), ptp::Status::out_of_range);
  EXPECT_EQ(q.saturations(), 1u);
  EXPECT_EQ(q.increment(1), Q16::max());
  EXPECT_EQ(q.push(pos(40001.0)), ptp::Status::ok);
  EXPECT_EQ(q.increment(1), ptp::from_double<Q16>(1.0));
  bool sat = false;
  EXPECT_EQ(q.error(pos(40000.0 - 1e6), sat), Q16::max());
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(q.error(pos(40000.0 + 1e6), sat), -Q16::max());
  EXPECT_TRUE(sat);
  // a scale that Q15.16 cannot apply is refused
  ptp::LookaheadQueue<Q16, 2, 0, ptp::Units::scaled> s;
  EXPECT_EQ(s.set_params({.units_per_count = 1e5}), ptp::Status::out_of_range);
}

}  // namespace
