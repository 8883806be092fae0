// SPDX-License-Identifier: MIT
#include <ptp/core/status.hpp>

#include <gtest/gtest.h>

#include <cstring>

namespace {

ptp::Status g_last = ptp::Status::ok;
int g_calls = 0;
void hook(const ptp::ErrorInfo& e) noexcept {
  g_last = e.status;
  ++g_calls;
}

TEST(Status, Classification) {
  using ptp::Status;
  EXPECT_TRUE(ptp::is_ok(Status::ok));
  EXPECT_TRUE(ptp::is_warning(Status::warn_convergence_bound));
  EXPECT_TRUE(ptp::is_usable(Status::warn_convergence_bound));
  EXPECT_FALSE(ptp::is_error(Status::warn_convergence_bound));
  EXPECT_TRUE(ptp::is_error(Status::invalid_parameter));
  EXPECT_EQ(ptp::worst(Status::ok, Status::warn_convergence_bound), Status::warn_convergence_bound);
  EXPECT_EQ(ptp::worst(Status::not_finite, Status::warn_convergence_bound), Status::not_finite);
  EXPECT_EQ(ptp::worst(Status::warn_convergence_bound, Status::inconsistent), Status::inconsistent);
  EXPECT_EQ(ptp::worst(Status::inconsistent, Status::not_finite), Status::inconsistent);  // first error wins
  EXPECT_STREQ(ptp::to_string(Status::ill_conditioned), "ill_conditioned");
}

// The values are part of the contract (logs, telemetry): fixed, and classified by range, not by
// their order in the enum.
TEST(Status, FixedValuesInRanges) {
  using ptp::Status;
  static_assert(static_cast<int>(Status::ok) == 0x00);
  static_assert(static_cast<int>(Status::warn_convergence_bound) == 0x10);
  static_assert(static_cast<int>(Status::invalid_parameter) == 0x40);
  static_assert(static_cast<int>(Status::buffer_full) == 0x48);
  for (int v = 0; v < 256; ++v) {
    const auto s = static_cast<Status>(v);
    EXPECT_EQ(ptp::is_warning(s), v >= 0x10 && v < 0x40) << v;
    EXPECT_EQ(ptp::is_error(s), v != 0 && !(v >= 0x10 && v < 0x40)) << v;  // unknown values are errors
  }
  for (auto s : {Status::warn_convergence_bound, Status::warn_dc_removed, Status::warn_targets_missed}) {
    EXPECT_TRUE(ptp::is_warning(s));
    EXPECT_STRNE(ptp::to_string(s), "unknown");
  }
  static_assert(static_cast<int>(Status::warn_targets_missed) == 0x12);
  for (auto s : {Status::invalid_parameter, Status::inconsistent, Status::not_finite, Status::out_of_range,
                 Status::ill_conditioned, Status::not_ready, Status::sensor_fault, Status::diverging,
                 Status::buffer_full}) {
    EXPECT_TRUE(ptp::is_error(s));
    EXPECT_STRNE(ptp::to_string(s), "unknown");
  }
  EXPECT_STREQ(ptp::to_string(static_cast<Status>(0x7F)), "unknown");
}

TEST(Status, HookSeesErrorsOnly) {
  ptp::set_error_hook(&hook);
  g_calls = 0;
  EXPECT_EQ(ptp::report(ptp::Status::warn_convergence_bound, "x"), ptp::Status::warn_convergence_bound);
  EXPECT_EQ(g_calls, 0);
  EXPECT_EQ(ptp::report(ptp::Status::sensor_fault, "x"), ptp::Status::sensor_fault);
  EXPECT_EQ(g_calls, 1);
  EXPECT_EQ(g_last, ptp::Status::sensor_fault);
  ptp::set_error_hook(nullptr);
  (void)ptp::report(ptp::Status::sensor_fault, "x");
  EXPECT_EQ(g_calls, 1);
}

}  // namespace
