// SPDX-License-Identifier: MIT
// PathGenerator: every point-to-point description stepped in integer counts equals its double
// evaluation (reference.hpp) within 0.01 count at every sample of a 1 m move at 1 nm counts, from
// anywhere on the travel and through the int32 wrap of the count; the holds before and after are
// exact; plans it cannot step are refused and change nothing.
#include <ptp/axis/path_generator.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

constexpr double kNm = 1e9;  // counts per m: 1 nm counts
const ptp::Position kNearWrap = ptp::Position::from_counts(std::int32_t{2147483647} - 400000000);

/// The largest |generator - double| in counts over n samples at period T.
template <class G, class M>
double worst_error(G& g, const M& move, ptp::Position origin, double T, std::int64_t n, double x0 = 0.0) {
  double worst = 0.0;
  for (std::int64_t k = 0; k < n; ++k) {
    const ptp::Position x = g.step();
    const double want = (move.at(static_cast<double>(k) * T).x - x0) * kNm;
    const double got = (x - origin).to_double() - x0 * kNm;
    worst = std::fmax(worst, std::fabs(got - want));
  }
  return worst;
}

TEST(PathGenerator, Poly5OverOneMetreAtOneNanometre) {
  for (const double T : {1e-3, 5e-5}) {  // 1 kHz and 20 kHz (a long move: 26000 samples)
    const ptp::Poly5Move m{0.0123, 1.0, 1.3};
    ptp::PathGenerator<3> g;
    ASSERT_EQ(g.plan(m, kNearWrap, {.counts_per_unit = kNm, .period = T}), ptp::Status::ok);
    const auto n = static_cast<std::int64_t>(1.4 / T);
    EXPECT_LT(worst_error(g, m, kNearWrap, T, n), 0.01) << T;  // the move crosses 2^31 counts
    EXPECT_EQ(g.final_position(), kNearWrap + ptp::Displacement::from_double(kNm));
    EXPECT_EQ(g.step(), g.final_position());  // the hold after the move is exact
    EXPECT_TRUE(g.done());
  }
  // backwards, 0.5 um counts (paper 1): the same
  const ptp::Poly5Move back{0.02, -0.3, 0.2};
  ptp::PathGenerator<3> g;
  ASSERT_EQ(g.plan(back, ptp::Position{}, {.counts_per_unit = 2e6, .period = 1e-3}), ptp::Status::ok);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k)
    worst = std::fmax(worst, std::fabs((g.step() - ptp::Position{}).to_double() - back.at(k * 1e-3).x * 2e6));
  EXPECT_LT(worst, 0.01);
}

TEST(PathGenerator, LimitedMovesJerkLimitedAndTrapezoidal) {
  const double T = 1e-4;
  for (const ptp::LimitedMove& m : {ptp::LimitedMove{0.005, 1.0, 2.0, 20.0, 400.0},     // all seven phases
                                    ptp::LimitedMove{0.0, -1.0, 2.0, 20.0, 0.0},        // trapezoidal
                                    ptp::LimitedMove{0.0, 0.004, 2.0, 20.0, 400.0},     // v, a not reached
                                    ptp::LimitedMove{0.0, 0.05, 2.0, 20.0, 4000.0}}) {  // v not reached
    ptp::PathGenerator<9> g;
    ASSERT_EQ(g.plan(m, kNearWrap, {.counts_per_unit = kNm, .period = T}), ptp::Status::ok);
    const auto n = static_cast<std::int64_t>((m.duration() + 0.01) / T);
    EXPECT_LT(worst_error(g, m, kNearWrap, T, n), 0.01) << m.distance << " " << m.max_jerk;
    EXPECT_EQ(g.step(), kNearWrap + ptp::Displacement::from_double(m.distance * kNm));
  }
  // the description itself: within its limits, at rest at both ends
  const ptp::LimitedMove m{0.0, 1.0, 2.0, 20.0, 400.0};
  double vmax = 0, amax = 0;
  for (double t = 0; t < m.duration(); t += 1e-4) {
    vmax = std::fmax(vmax, std::fabs(m.at(t).v));
    amax = std::fmax(amax, std::fabs(m.at(t).a));
  }
  EXPECT_NEAR(vmax, 2.0, 1e-9);
  EXPECT_NEAR(amax, 20.0, 1e-9);
  EXPECT_NEAR(m.at(m.duration() - 1e-9).x, 1.0, 1e-9);
  EXPECT_NEAR(m.at(m.duration() - 1e-9).v, 0.0, 1e-6);
}

TEST(PathGenerator, OverlappingSequences) {
  ptp::MoveSequence<4> s(0.1);  // starts at 0.1 m from the origin
  ASSERT_EQ(s.add({0.0, 0.4, 0.3}), ptp::Status::ok);
  ASSERT_EQ(s.add({0.2, -0.25, 0.3}), ptp::Status::ok);  // overlaps the first
  ASSERT_EQ(s.add({0.6, 0.5, 0.1}), ptp::Status::ok);    // after a rest
  ptp::PathGenerator<10> g;
  const double T = 1e-4;
  ASSERT_EQ(g.plan(s, kNearWrap, {.counts_per_unit = kNm, .period = T}), ptp::Status::ok);
  EXPECT_LT(worst_error(g, s, kNearWrap, T, static_cast<std::int64_t>(0.8 / T)), 0.01);
  EXPECT_EQ(g.final_position(), kNearWrap + ptp::Displacement::from_double(0.75 * kNm));
  // restart: the same path again
  g.restart();
  EXPECT_EQ(g.step(), kNearWrap + ptp::Displacement::from_double(0.1 * kNm));
}

TEST(PathGenerator, RefusedPlansChangeNothing) {
  ptp::PathGenerator<3> g;
  ASSERT_EQ(g.plan(ptp::Poly5Move{0.0, 1.0, 1.0}, ptp::Position{}, {.counts_per_unit = kNm, .period = 1e-3}),
            ptp::Status::ok);
  const auto before = g.final_position();
  // 3 m at 1 nm counts: beyond a Displacement's 2^31 counts
  EXPECT_EQ(g.plan(ptp::Poly5Move{0.0, 3.0, 1.0}, ptp::Position{}, {.counts_per_unit = kNm, .period = 1e-3}),
            ptp::Status::out_of_range);
  EXPECT_EQ(g.plan(ptp::Poly5Move{0.0, 1.0, -1.0}, ptp::Position{}, {.counts_per_unit = kNm, .period = 1e-3}),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(g.plan(ptp::Poly5Move{0.0, 1.0, 1.0}, ptp::Position{}, {.counts_per_unit = kNm, .period = 0.0}),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(g.final_position(), before);
  ptp::MoveSequence<4> s(0.0);  // more pieces than the generator holds
  for (int i = 0; i < 3; ++i) ASSERT_EQ(s.add({0.1 * i, 0.01, 0.05}), ptp::Status::ok);
  EXPECT_EQ(g.plan(s, ptp::Position{}, {.counts_per_unit = kNm, .period = 1e-3}), ptp::Status::buffer_full);
  EXPECT_EQ(g.final_position(), before);
}

}  // namespace
