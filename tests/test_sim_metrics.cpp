// SPDX-License-Identifier: MIT
#include <ptp/sim/metrics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace ptp::sim;

TEST(Metrics, BasicStatistics) {
  const std::vector<double> e{1, -3, 2, 0};
  EXPECT_EQ(max_abs(e), 3.0);
  EXPECT_DOUBLE_EQ(rms(e), std::sqrt(14.0 / 4));
  EXPECT_EQ(rms(std::vector<double>{}), 0.0);
  const std::vector<double> a{1, 2, 3}, b{1, 0, 6, 99};
  EXPECT_EQ(ssd(a, b), 4.0 + 9.0);  // common length only
  EXPECT_DOUBLE_EQ(steady_state_error(std::vector<double>{9, 9, 1, 3}, 2), 2.0);
}

TEST(Metrics, OvershootInMoveDirection) {
  const std::vector<double> up{0, 1, 2.05, 1.98, 2.01}, down{0, -1, -2.1, -1.9};
  EXPECT_NEAR(overshoot(up, 0.0, 2.0), 0.05, 1e-12);
  EXPECT_NEAR(overshoot(down, 0.0, -2.0), 0.1, 1e-12);
  EXPECT_EQ(overshoot(std::vector<double>{0, 1, 1.9}, 0.0, 2.0), 0.0);  // undershoot is not overshoot
}

TEST(Metrics, SettleTimeCountsFromMoveEnd) {
  // T = 1 ms, move ends at 3 ms; |e| > 5 last at sample 6 -> settled from 7 ms -> 4 ms
  const std::vector<double> e{100, 50, 20, 9, 4, 3, 6, 2, 1, 0};
  EXPECT_NEAR(settle_time(e, 1e-3, 3e-3, 5.0), 4e-3, 1e-15);
  const std::vector<double> quiet{100, 50, 20, 4, 4, 3, 1};
  EXPECT_EQ(settle_time(quiet, 1e-3, 3e-3, 5.0), 0.0);
  const std::vector<double> never{100, 50, 20, 9, 9, 9};
  EXPECT_NEAR(settle_time(never, 1e-3, 3e-3, 5.0), 3e-3, 1e-15);
}

TEST(Metrics, RadialErrorOfCircle) {
  std::vector<double> x, y, xr, yr;
  for (int k = 0; k < 360; ++k) {
    const double th = k * 3.141592653589793 / 180;
    const double r = 5.0 + (k == 90 ? 0.3 : 0.0) - (k == 200 ? 0.4 : 0.0);
    x.push_back(r * std::cos(th));
    y.push_back(r * std::sin(th));
    xr.push_back(5.0 * std::cos(th));
    yr.push_back(5.0 * std::sin(th));
  }
  EXPECT_NEAR(max_radial_error(x, y, 5.0), 0.4, 1e-12);
  EXPECT_NEAR(max_radial_error_vs(x, y, xr, yr), 0.4, 1e-12);
}

TEST(Metrics, SquareOvershootOutsideTheDiamond) {
  const std::vector<double> x{1.0, 0.5, 0.0, 1.1}, y{0.0, 0.5, 1.0, 0.1};
  EXPECT_NEAR(square_overshoot(x, y, 1.0), 0.2, 1e-12);  // |1.1| + |0.1| - 1 along the axis
  EXPECT_EQ(square_overshoot(std::vector<double>{0.2}, std::vector<double>{0.2}, 1.0), 0.0);
}

TEST(Metrics, CrossingLagInterpolates) {
  std::vector<double> r, x;
  for (int k = 0; k < 20; ++k) {
    r.push_back(k);
    x.push_back(k - 2.5);
  }
  EXPECT_NEAR(crossing_lag(r, x, 10.0, 1e-3), 2.5e-3, 1e-12);
  EXPECT_LT(crossing_lag(r, std::vector<double>(20, 0.0), 10.0, 1e-3), 0.0);
}

}  // namespace
