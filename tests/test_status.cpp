#include <ptp/status.hpp>

#include <gtest/gtest.h>

#include <cstring>

namespace {

ptp::Status g_last = ptp::Status::ok;
int g_calls = 0;
void hook(ptp::Status s, const char*) noexcept {
  g_last = s;
  ++g_calls;
}

TEST(Status, Classification) {
  using ptp::Status;
  EXPECT_TRUE(ptp::is_ok(Status::ok));
  EXPECT_TRUE(ptp::is_warning(Status::warn_convergence_bound));
  EXPECT_TRUE(ptp::is_usable(Status::warn_saturated));
  EXPECT_TRUE(ptp::is_error(Status::invalid_parameter));
  EXPECT_FALSE(ptp::is_error(Status::warn_clamped));
  EXPECT_EQ(ptp::worst(Status::ok, Status::warn_clamped), Status::warn_clamped);
  EXPECT_EQ(ptp::worst(Status::not_finite, Status::warn_clamped), Status::not_finite);
  EXPECT_EQ(ptp::worst(Status::warn_saturated, Status::inconsistent), Status::inconsistent);
  EXPECT_STREQ(ptp::to_string(Status::ill_conditioned), "ill_conditioned");
}

TEST(Status, HookSeesErrorsOnly) {
  ptp::set_error_hook(&hook);
  g_calls = 0;
  EXPECT_EQ(ptp::report(ptp::Status::warn_saturated, "x"), ptp::Status::warn_saturated);
  EXPECT_EQ(g_calls, 0);
  EXPECT_EQ(ptp::report(ptp::Status::sensor_fault, "x"), ptp::Status::sensor_fault);
  EXPECT_EQ(g_calls, 1);
  EXPECT_EQ(g_last, ptp::Status::sensor_fault);
  ptp::set_error_hook(nullptr);
  (void)ptp::report(ptp::Status::sensor_fault, "x");
  EXPECT_EQ(g_calls, 1);
}

}  // namespace
