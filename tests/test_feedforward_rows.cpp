// SPDX-License-Identifier: MIT
// design::FeedforwardRows: the regressor rows of our feedforward's fit (ptp_paper1 and ptp_tune ff
// both fit with them) against their definitions, and what it refuses.
#include <ptp/design/feedforward_rows.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using ptp::design::FeedforwardColumns;
using ptp::design::FeedforwardRows;

// A quintic move of 2000 counts over 40 samples inside 80 (rest before and after).
std::vector<double> move() {
  std::vector<double> x(80);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double u = std::clamp((static_cast<double>(k) - 20.0) / 40.0, 0.0, 1.0);
    x[k] = 2000.0 * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
  }
  return x;
}

TEST(FeedforwardRows, EachColumnIsItsDefinition) {
  const std::vector<double> x = move();
  const FeedforwardColumns c{
      .n1 = 3, .n2 = 2, .tail = true, .tail_pole = 0.95, .friction = true, .friction_band = 4.0};
  std::vector<double> work(FeedforwardRows::work_size(x.size(), c));
  FeedforwardRows rows;
  ASSERT_EQ(rows.set(x, c, work), ptp::Status::ok);
  ASSERT_EQ(rows.columns(), 7u);
  // the blocks stepped by hand, as the loop steps them
  ptp::OnePoleTail<double> tail;
  ASSERT_EQ(tail.set_params({.pole = 0.95, .gain = 1.0}), ptp::Status::ok);
  ptp::FrictionFeedforward<double, 1> fr;
  ASSERT_EQ(fr.set_params({.pole = 0.95, .gain = 1.0, .rate_band = 4.0}), ptp::Status::ok);
  const auto at = [&](long k) { return x[static_cast<std::size_t>(std::clamp(k, 0L, 79L))]; };
  std::vector<double> r(7);
  for (long k = 0; k < 80; ++k) {
    rows.row(k, r);
    for (long i = 0; i < 5; ++i)
      EXPECT_EQ(r[static_cast<std::size_t>(i)], at(k - 2 + i) - at(k - 3 + i)) << k;
    EXPECT_EQ(r[5], tail.step_increment(
                        k > 0 ? x[static_cast<std::size_t>(k)] - x[static_cast<std::size_t>(k - 1)] : 0.0))
        << k;
    EXPECT_EQ(r[6], fr.step_increment(at(k + 1) - at(k))) << k;
  }
  EXPECT_EQ(rows.at(-5), x.front());
  EXPECT_EQ(rows.at(500), x.back());
}

TEST(FeedforwardRows, WithoutTheExtraColumnsOnlyTheIncrements) {
  const std::vector<double> x = move();
  FeedforwardRows rows;
  ASSERT_EQ(rows.set(x, {.n1 = 2, .n2 = 0}, {}), ptp::Status::ok);  // no work needed
  ASSERT_EQ(rows.columns(), 2u);
  std::vector<double> r(2);
  rows.row(40, r);
  EXPECT_EQ(r[0], x[39] - x[38]);
  EXPECT_EQ(r[1], x[40] - x[39]);
}

TEST(FeedforwardRows, RefusesWhatItCannotFormAndWritesNothing) {
  const std::vector<double> x = move();
  std::vector<double> work(2 * x.size());
  FeedforwardRows rows;
  EXPECT_EQ(rows.set(x, {.n1 = 0, .n2 = 4}, work), ptp::Status::invalid_parameter);
  EXPECT_EQ(rows.set(x, {.n1 = 40, .n2 = 25}, work), ptp::Status::invalid_parameter);  // > 64 taps
  EXPECT_EQ(rows.set(x, {.n1 = 3, .n2 = 2, .tail = true, .tail_pole = 1.5}, work),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(rows.set({}, {.n1 = 3, .n2 = 2}, work), ptp::Status::out_of_range);
  const FeedforwardColumns both{.n1 = 3, .n2 = 2, .tail = true, .tail_pole = 0.9, .friction = true};
  std::vector<double> short_work(2 * x.size() - 1);
  EXPECT_EQ(rows.set(x, both, short_work), ptp::Status::out_of_range);
  EXPECT_FALSE(rows.ready());
  std::vector<double> r(7, -1.0);
  rows.row(10, r);  // not ready: nothing written
  for (double v : r) EXPECT_EQ(v, -1.0);
  ASSERT_EQ(rows.set(x, both, work), ptp::Status::ok);
  std::vector<double> too_short(6, -1.0);
  rows.row(10, too_short);  // a row that does not fit: nothing written
  for (double v : too_short) EXPECT_EQ(v, -1.0);
  rows.row(80, r);  // outside the cycle: nothing written
  for (double v : r) EXPECT_EQ(v, -1.0);
}

}  // namespace
