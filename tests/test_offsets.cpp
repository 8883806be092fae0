// SPDX-License-Identifier: MIT
// Both papers at any place of the travel: the axis's sensors read their counts far from the
// count's origin (0, +-100 mm, +-1 m, and a move through the int32 wrap of the count), the plant's
// physics unchanged. Every block sees errors, increments and rates formed in integers, so the
// results equal those at the origin bit for bit, in Q15.16 and in float (where a float of the
// absolute position would have lost them: docs/blocks.md, "Positions").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "../examples/paper1/scenario.hpp"
#include "../examples/paper2/scenario.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

// --- paper 1: 0.5 um counts -------------------------------------------------------------------
// 100 mm, 1 m, both signs, and 2000 counts below 2^31: the 2 mm move (4000 counts) crosses it
const std::int64_t kP1Offsets[] = {200000, -200000, 2000000, -2000000, (std::int64_t{1} << 31) - 2000};

template <class T>
paper1::IlcResult<T> ilc_at(std::int64_t origin) {
  paper1::Setup s;
  s.ilc_cycles = 6;
  s.origin_counts = origin;
  return paper1::run_ilc<T>(s);
}
template <class T>
void expect_same_ilc(const paper1::IlcResult<T>& a, const paper1::IlcResult<T>& b, std::int64_t origin) {
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  for (std::size_t c = 0; c < a.cycles.size(); ++c) {
    EXPECT_EQ(a.cycles[c].max_err_um, b.cycles[c].max_err_um) << origin << " cycle " << c + 1;
    EXPECT_EQ(a.cycles[c].overshoot_um, b.cycles[c].overshoot_um) << origin << " cycle " << c + 1;
    EXPECT_EQ(a.cycles[c].settle_ms, b.cycles[c].settle_ms) << origin << " cycle " << c + 1;
  }
  EXPECT_EQ(a.vhat_units, b.vhat_units) << origin;  // the learned signal, sample for sample
}
TEST(Offsets, Paper1IlcQ16AndFloatAreTheSameEverywhere) {
  const auto q0 = ilc_at<Q16>(0);
  const auto f0 = ilc_at<float>(0);
  EXPECT_LT(q0.cycles.back().max_err_um, 0.5 * q0.cycles.front().max_err_um);  // it does learn
  for (const std::int64_t o : kP1Offsets) {
    expect_same_ilc(ilc_at<Q16>(o), q0, o);
    expect_same_ilc(ilc_at<float>(o), f0, o);
  }
}

template <class T>
paper1::Trace fir_at(std::int64_t origin) {
  paper1::Setup s;
  s.origin_counts = origin;
  paper1::Moves m(0.0);
  EXPECT_EQ(m.add({s.pre_roll_s, 0.002, 0.015}), ptp::Status::ok);
  EXPECT_EQ(m.add_to(-0.002, 0.1, 0.02), ptp::Status::ok);
  std::vector<double> c(paper1::kExampleFirCoeffs.begin(), paper1::kExampleFirCoeffs.end());
  c.push_back(1.07);  // the tail's gain
  return paper1::run_our_fir<T>(s, c, m, 0.2, 1);
}
TEST(Offsets, Paper1FirSmcQ16AndFloatAreTheSameEverywhere) {
  const auto q0 = fir_at<Q16>(0), f0 = fir_at<float>(0);
  ASSERT_EQ(q0.x.size(), 200u);
  // the comparison sees a difference where there is one: the same counts with the plant's own
  // physics 4 mm on (another phase of its cogging and ripple) give another path
  paper1::Setup moved;
  paper1::Moves m(0.004);
  ASSERT_EQ(m.add({moved.pre_roll_s, 0.002, 0.015}), ptp::Status::ok);
  ASSERT_EQ(m.add_to(0.002, 0.1, 0.02), ptp::Status::ok);
  std::vector<double> c(paper1::kExampleFirCoeffs.begin(), paper1::kExampleFirCoeffs.end());
  c.push_back(1.07);
  EXPECT_NE(paper1::run_our_fir<Q16>(moved, c, m, 0.2, 1).u_smc, q0.u_smc);
  for (const std::int64_t o : kP1Offsets) {
    const auto q = fir_at<Q16>(o), f = fir_at<float>(o);
    EXPECT_EQ(q.x, q0.x) << o;  // the stage's path
    EXPECT_EQ(q.u_ff, q0.u_ff) << o;
    EXPECT_EQ(q.u_smc, q0.u_smc) << o;
    EXPECT_EQ(f.x, f0.x) << o;
    EXPECT_EQ(f.u_ff, f0.u_ff) << o;
    EXPECT_EQ(f.u_smc, f0.u_smc) << o;
  }
}

// --- paper 2: the laser's 1.24 nm counts (and 1 nm for the int32 wrap) -------------------------
const paper2::Design& design() {
  static const paper2::Design d = paper2::run_design(paper2::Friction::lugre);
  return d;
}
template <class T>
paper2::XYTrace circle_b_at(double origin_m, double laser_m = 1.24e-9) {
  paper2::Design d = design();
  d.machine.origin_m = origin_m;
  d.machine.x.laser.resolution = d.machine.y.laser.resolution = laser_m;
  // circle B (1 um at 0.5 Hz) for 0.6 s, then a 100 nm step on X while Y holds
  const auto a = paper2::run_xy<T>(d, paper2::Ctrl::cm_nctf, paper2::circle_axis(1.0, 0.5, false),
                                   paper2::circle_axis(1.0, 0.5, true), 600.0);
  const paper2::AxisRef step{paper2::AxisRef::step, {}, {}, 0.0, 0.1, 10.0}, hold{};
  const auto b = paper2::run_xy<T>(d, paper2::Ctrl::cm_nctf, step, hold, 200.0);
  paper2::XYTrace t = a;
  t.x.insert(t.x.end(), b.x.begin(), b.x.end());
  t.ux.insert(t.ux.end(), b.ux.begin(), b.ux.end());
  return t;
}
template <class T>
void expect_same_xy(const paper2::XYTrace& a, const paper2::XYTrace& b, double origin) {
  EXPECT_EQ(a.x, b.x) << origin;
  EXPECT_EQ(a.y, b.y) << origin;
  EXPECT_EQ(a.ux, b.ux) << origin;
  EXPECT_EQ(a.uy, b.uy) << origin;
}
TEST(Offsets, Paper2CmNctfQ16AndFloatAreTheSameEverywhere) {
  const auto q0 = circle_b_at<Q16>(0.0), f0 = circle_b_at<float>(0.0);
  ASSERT_EQ(q0.ux.size(), 4000u);
  EXPECT_NE(q0.ux, f0.ux);  // the two scalars do differ: each is compared with itself below
  for (const double o : {0.1, -0.1, 1.0, -1.0, 0.3}) {
    expect_same_xy<Q16>(circle_b_at<Q16>(o), q0, o);
    expect_same_xy<float>(circle_b_at<float>(o), f0, o);
  }
  // the nm figures themselves (the tracking error of circle B): the same at 300 mm in float
  const auto at300 = circle_b_at<float>(0.3);
  const auto r0 = paper2::contour(f0, 200.0, 600.0, 1.0).radial_um;
  const auto r300 = paper2::contour(at300, 200.0, 600.0, 1.0).radial_um;
  EXPECT_EQ(r300, r0);
  EXPECT_GT(r0, 0.0);
}
TEST(Offsets, Paper2ThroughTheInt32WrapOfANanometreCount) {
  // a 1 nm laser: its count wraps at 2^31 nm (2.147 m); the axis 0.5 um below it, circle B's 1 um
  // radius takes the table across it and back every period
  const double wrap_m = 2147483648.0 * 1e-9 - 0.5e-6;
  expect_same_xy<Q16>(circle_b_at<Q16>(wrap_m, 1e-9), circle_b_at<Q16>(0.0, 1e-9), wrap_m);
  expect_same_xy<float>(circle_b_at<float>(wrap_m, 1e-9), circle_b_at<float>(0.0, 1e-9), wrap_m);
}

}  // namespace
