// SPDX-License-Identifier: MIT
// SensorGuard: readings refused when flagged, outside the travel or jumping, re-armed by readings
// that agree (docs/robustness.md). The guarded loops are in test_robustness.cpp.
#include <ptp/machine/sensor_guard.hpp>

#include <gtest/gtest.h>

#include "scalar_helpers.hpp"

namespace {

using ptp::test::pos;

TEST(SensorGuard, RejectsInvalidOutOfTravelAndJumpsThenRearms) {
  ptp::SensorGuard g;
  EXPECT_EQ(g.set_params({.max_jump_counts = 0.0}), ptp::Status::invalid_parameter);
  EXPECT_EQ(g.set_params({.max_jump_counts = 10.0, .travel_span_counts = -1.0}),
            ptp::Status::invalid_parameter);
  ASSERT_EQ(g.set_params({.max_jump_counts = 10.0,
                          .travel_min_counts = -1000.0,
                          .travel_span_counts = 2000.0,
                          .rearm_samples = 3}),
            ptp::Status::ok);
  EXPECT_EQ(g.check(pos(5.0)), ptp::Status::ok);
  EXPECT_EQ(g.check(pos(6.0), false), ptp::Status::sensor_fault);  // the sensor flags it (a lost beam)
  EXPECT_EQ(g.check(pos(6.0), false), ptp::Status::sensor_fault);
  EXPECT_EQ(g.check(pos(6.0), false), ptp::Status::sensor_fault);
  EXPECT_EQ(g.check(pos(5000.0)), ptp::Status::sensor_fault);  // outside the travel
  EXPECT_EQ(g.last(), pos(5.0));
  EXPECT_EQ(g.check(pos(12.0)), ptp::Status::ok);             // within max_jump of 5 (after 4 missed)
  EXPECT_EQ(g.check(pos(300.0)), ptp::Status::sensor_fault);  // a single-sample glitch
  EXPECT_EQ(g.check(pos(14.0)), ptp::Status::ok);             // back: accepted at once
  // a real offset: consistent readings far away are accepted after rearm_samples
  EXPECT_EQ(g.check(pos(500.0)), ptp::Status::sensor_fault);
  EXPECT_EQ(g.check(pos(502.0)), ptp::Status::sensor_fault);
  EXPECT_EQ(g.check(pos(503.0)), ptp::Status::ok);
  EXPECT_EQ(g.last(), pos(503.0));
  EXPECT_EQ(g.faults(), 7u);
  // after an outage the plausible change grows with the samples missed
  EXPECT_EQ(g.check(pos(0.0), false), ptp::Status::sensor_fault);
  EXPECT_EQ(g.check(pos(0.0), false), ptp::Status::sensor_fault);
  EXPECT_EQ(g.check(pos(528.0)), ptp::Status::ok);  // 25 after 2 missed samples: within 3 x 10
}

// The checks are integer differences: the same verdicts across the 2^31 wrap of the count, and
// with a travel that itself crosses it.
TEST(SensorGuard, TheSameVerdictsAcrossTheWrap) {
  ptp::SensorGuard g;
  const double w = 2147483648.0;  // 2^31: where an int32 count wraps
  ASSERT_EQ(
      g.set_params({.max_jump_counts = 10.0, .travel_min_counts = w - 500.0, .travel_span_counts = 1000.0}),
      ptp::Status::ok);
  EXPECT_EQ(g.check(pos(w - 4.0)), ptp::Status::ok);
  EXPECT_EQ(g.check(pos(w + 4.0)), ptp::Status::ok);              // 8 counts on, across the wrap
  EXPECT_EQ(g.check(pos(w + 40.0)), ptp::Status::sensor_fault);   // a jump
  EXPECT_EQ(g.check(pos(w + 600.0)), ptp::Status::sensor_fault);  // outside the travel
  EXPECT_EQ(g.check(pos(w - 600.0)), ptp::Status::sensor_fault);
  EXPECT_EQ(g.check(pos(w + 10.0)), ptp::Status::ok);
}

}  // namespace
