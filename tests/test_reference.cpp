// SPDX-License-Identifier: MIT
#include <ptp/axis/reference.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(Poly5Move, PaperOneBaseMoveFigures) {
  const ptp::Poly5Move m{0.0, 0.002, 0.015};
  EXPECT_EQ(m.at(-1.0).x, 0.0);
  EXPECT_EQ(m.at(0.0).x, 0.0);
  EXPECT_EQ(m.at(0.02).x, 0.002);
  EXPECT_NEAR(m.at(0.0075).x, 0.001, 1e-15);  // symmetric: half way at half time
  EXPECT_NEAR(m.at(0.0075).v, 0.25, 1e-12);   // paper: 0.25 m/s top speed
  EXPECT_NEAR(m.peak_velocity(), 0.25, 1e-12);
  EXPECT_NEAR(m.peak_acceleration(), 51.3, 0.1);  // paper quotes 50.12 m/s^2 (5.2 g)
  const double ua = 0.5 - std::sqrt(3.0) / 6.0;   // where the acceleration peaks
  EXPECT_NEAR(m.at(ua * 0.015).a, m.peak_acceleration(), 1e-9);
  // case 1: 8 mm in 25 ms is about 7.5 g
  const ptp::Poly5Move c1{0.0, 0.008, 0.025};
  EXPECT_NEAR(c1.peak_acceleration() / 9.81, 7.5, 0.1);
  EXPECT_NEAR(c1.peak_velocity(), 0.6, 1e-12);
}

TEST(Poly5Move, DerivativesMatchFiniteDifferences) {
  const ptp::Poly5Move m{0.003, -0.004, 0.02};
  const double h = 1e-7;
  for (double t = 0.0035; t < 0.023; t += 0.0011) {
    EXPECT_NEAR(m.at(t).v, (m.at(t + h).x - m.at(t - h).x) / (2 * h), 1e-6);
    EXPECT_NEAR(m.at(t).a, (m.at(t + h).v - m.at(t - h).v) / (2 * h), 1e-3);
  }
}

TEST(MoveSequence, CaseTwoForwardThenBack) {
  ptp::MoveSequence<4> seq(0.0);
  ASSERT_EQ(seq.add_to(0.002, 0.0, 0.015), ptp::Status::ok);
  ASSERT_EQ(seq.add_to(-0.002, 0.2, 0.020), ptp::Status::ok);
  EXPECT_EQ(seq.size(), 2u);
  EXPECT_NEAR(seq.at(0.1).x, 0.002, 1e-15);
  EXPECT_NEAR(seq.at(0.21).x, 0.0, 1e-15);
  EXPECT_NEAR(seq.at(0.3).x, -0.002, 1e-15);
  EXPECT_NEAR(seq.final_position(), -0.002, 1e-15);
  EXPECT_NEAR(seq.end_time(), 0.22, 1e-15);
  EXPECT_NEAR(seq.at_sample(210, 1e-3).x, seq.at(0.21).x, 1e-15);
  ASSERT_EQ(seq.add({0, 1, 0.0}), ptp::Status::invalid_parameter);  // zero duration
  ASSERT_EQ(seq.add({0, 1, 1}), ptp::Status::ok);
  ASSERT_EQ(seq.add({0, 1, 1}), ptp::Status::ok);
  EXPECT_EQ(seq.add({0, 1, 1}), ptp::Status::buffer_full);
}

TEST(Sine, CircleFromSineAndCosine) {
  const ptp::Sine x{0.005, 0.5, 0.0, 0.0}, y{0.005, 0.5, 3.141592653589793 / 2, 0.0};
  for (double t = 0; t < 2.0; t += 0.013) {
    EXPECT_NEAR(std::hypot(x.at(t).x, y.at(t).x), 0.005, 1e-15);
    EXPECT_NEAR(std::hypot(x.at(t).v, y.at(t).v), 0.005 * 3.141592653589793, 1e-12);  // 15.71 mm/s
  }
  EXPECT_EQ((ptp::Sine{1, 0, 0, 0}).validate(), ptp::Status::invalid_parameter);
}

TEST(Triangle, ShapeAndSlope) {
  const ptp::Triangle t{0.005, 0.9, 0.0, 0.0};
  EXPECT_NEAR(t.at(0.0).x, -0.005, 1e-15);
  EXPECT_NEAR(t.at(0.45).x, 0.005, 1e-12);
  EXPECT_NEAR(t.at(0.225).x, 0.0, 1e-12);
  EXPECT_NEAR(t.at(0.9).x, -0.005, 1e-12);
  EXPECT_NEAR(t.at(0.1).v, 4 * 0.005 / 0.9, 1e-12);
  EXPECT_NEAR(t.at(0.5).v, -4 * 0.005 / 0.9, 1e-12);
  const ptp::Triangle q{0.005, 0.9, 0.25, 0.0};  // quarter period later: starts at 0, rising
  EXPECT_NEAR(q.at(0.0).x, 0.0, 1e-12);
  // X and Y a quarter apart trace |x| + |y| = A
  for (double s = 0; s < 1.8; s += 0.01)
    EXPECT_NEAR(std::fabs(t.at(s).x) + std::fabs(q.at(s).x), 0.005, 1e-12);
}

}  // namespace
