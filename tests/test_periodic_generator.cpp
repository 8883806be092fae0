// SPDX-License-Identifier: MIT
// PeriodicGenerator: the sine and the triangle stepped in integer counts equal their double
// evaluation within 0.01 count on a 0.5 m amplitude at 1 nm counts (a 1 m stroke) over a million
// samples; the phase never drifts from the sample count; refused plans.
#include <ptp/axis/periodic_generator.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

constexpr double kNm = 1e9;
const ptp::Position kOrigin = ptp::Position::from_counts(std::int32_t{2147483000});  // near the wrap

template <class W>
double worst_error(const W& w, double T, std::int64_t n) {
  ptp::PeriodicGenerator g;
  EXPECT_EQ(g.plan(w, kOrigin, {.counts_per_unit = kNm, .period = T}), ptp::Status::ok);
  double worst = 0.0;
  for (std::int64_t k = 0; k < n; ++k) {
    const double got = (g.step() - kOrigin).to_double();
    const double want = w.at(static_cast<double>(k) * T).x * kNm;
    worst = std::fmax(worst, std::fabs(got - want));
  }
  return worst;
}

TEST(PeriodicGenerator, SineOverAMetreStroke) {
  EXPECT_LT(worst_error(ptp::Sine{0.5, 0.7, 0.3, 0.01}, 1e-4, 1000000), 0.01);  // 100 s at 10 kHz
  EXPECT_LT(worst_error(ptp::Sine{0.5, 13.0, -2.0, 0.0}, 2e-4, 200000), 0.01);
  // the shape alone: sin to 2e-14 of the amplitude over the whole turn
  double worst = 0.0;
  for (std::uint64_t i = 0; i < 200000; ++i) {
    const std::uint64_t p = i * 92233720368547ull;  // 2^64 / 200000
    const double s = static_cast<double>(ptp::PeriodicGenerator::sine_q62(p)) * 0x1p-62;
    worst = std::fmax(worst, std::fabs(s - std::sin(6.283185307179586 * static_cast<double>(p) * 0x1p-64)));
  }
  EXPECT_LT(worst, 3e-14);
}

TEST(PeriodicGenerator, TriangleOverAMetreStroke) {
  EXPECT_LT(worst_error(ptp::Triangle{0.5, 0.9, 0.25, 0.0}, 1e-4, 1000000), 0.01);
  EXPECT_LT(worst_error(ptp::Triangle{0.001, 1.801, 0.5, 0.2}, 2e-4, 100000), 0.01);
}

TEST(PeriodicGenerator, RefusedPlans) {
  ptp::PeriodicGenerator g;
  EXPECT_EQ(g.plan(ptp::Sine{2.5, 1.0, 0.0, 0.0}, kOrigin, {.counts_per_unit = kNm, .period = 1e-3}),
            ptp::Status::out_of_range);  // 2.5 m from its centre: beyond a Displacement's 2^31 counts
  EXPECT_EQ(g.plan(ptp::Sine{0.1, 600.0, 0.0, 0.0}, kOrigin, {.counts_per_unit = kNm, .period = 1e-3}),
            ptp::Status::out_of_range);  // beyond Nyquist
  EXPECT_EQ(g.plan(ptp::Triangle{0.1, -1.0, 0.0, 0.0}, kOrigin, {.counts_per_unit = kNm, .period = 1e-3}),
            ptp::Status::invalid_parameter);
}

}  // namespace
