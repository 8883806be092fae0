// SPDX-License-Identifier: MIT
// The parameter contract: standalone structs that configure every scalar type, field lists that
// drive validation, and diagnostics that name the block, the field and the element.
#include <ptp/core/params.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <tuple>

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
using Q15 = ptp::fixed<std::int16_t, 15>;

std::string describe(const ptp::ErrorInfo& e) {
  return std::string(ptp::to_string(e.status)) + " " + e.where + "." + e.field + "[" +
         std::to_string(e.index) + "]";
}

// One constexpr parameter set configures float, double and the fixed types alike.
constexpr ptp::PControlParams kP{.kp = 3.2768, .output_limit = 1000.0};
constexpr ptp::SlidingModeParams kSmc{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0};
constexpr ptp::FirParams<5> kFir{.w = {1.0, -2.0, 0.5, 3.0, -2.5}};  // sum w = 0 (eq. 16)
static_assert(ptp::is_ok(kP.validate()) && ptp::is_ok(kSmc.validate()) && ptp::is_ok(kFir.validate()),
              "validation runs at compile time");

template <class T>
class ParamsAllTypes : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(ParamsAllTypes, Types);

TYPED_TEST(ParamsAllTypes, OneParameterSetConfiguresEveryScalarType) {
  using T = TypeParam;
  ptp::PControl<T> p;
  ptp::SlidingMode<T> smc;
  ptp::Fir<T, 3, 2> fir;
  EXPECT_EQ(p.set_params(kP), ptp::Status::ok);
  EXPECT_EQ(smc.set_params(kSmc), ptp::Status::ok);
  EXPECT_EQ(fir.set_params(kFir), ptp::Status::ok);
  EXPECT_TRUE(p.ready() && smc.ready() && fir.ready());
  EXPECT_EQ(p.last_error().status, ptp::Status::ok);
}

// Four different mistakes read four different ways: block, field, element and status.
TEST(Params, DiagnosticsNameBlockFieldAndElement) {
  ptp::PControl<float> p;
  ptp::SlidingMode<float> smc;
  ptp::Fir<float, 3, 2> fir;
  ptp::OnePoleTail<float> tail;
  std::vector<std::string> seen;

  EXPECT_EQ(p.set_params({.kp = -1.0}), ptp::Status::invalid_parameter);
  seen.push_back(describe(p.last_error()));
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = std::nan("")}),
            ptp::Status::not_finite);
  seen.push_back(describe(smc.last_error()));
  EXPECT_EQ(fir.set_params({.w = {0.0, 0.0, 0.0, 2e6, 0.0}}), ptp::Status::invalid_parameter);
  seen.push_back(describe(fir.last_error()));
  EXPECT_EQ(tail.set_params({.pole = 1.0, .gain = 0.5}), ptp::Status::invalid_parameter);
  seen.push_back(describe(tail.last_error()));

  EXPECT_EQ(seen[0], "invalid_parameter PControl.kp[-1]");
  EXPECT_EQ(seen[1], "not_finite SlidingMode.f_max[-1]");
  EXPECT_EQ(seen[2], "invalid_parameter Fir.w[3]");
  EXPECT_EQ(seen[3], "invalid_parameter OnePoleTail.pole[-1]");
  // a later accepted set clears the diagnostic
  ASSERT_EQ(p.set_params(kP), ptp::Status::ok);
  EXPECT_EQ(p.last_error().status, ptp::Status::ok);
}

ptp::ErrorInfo g_hooked{};
int g_hook_calls = 0;
void hook(const ptp::ErrorInfo& e) noexcept {
  g_hooked = e;
  ++g_hook_calls;
}

TEST(Params, TheErrorHookSeesTheField) {
  ptp::set_error_hook(&hook);
  g_hook_calls = 0;
  ptp::FirIncrement<double, 2, 1> inc;
  EXPECT_EQ(inc.set_params({.c = {0.0, std::nan(""), 0.0}}), ptp::Status::not_finite);
  ptp::set_error_hook(nullptr);
  EXPECT_EQ(g_hook_calls, 1);
  EXPECT_STREQ(g_hooked.where, "FirIncrement");
  EXPECT_STREQ(g_hooked.field, "c");
  EXPECT_EQ(g_hooked.index, 1);
}

// What docs/robustness.md promises: gains are capped at max_coefficient (1e6) for every type.
TEST(Params, GainsBeyondTheCapAreRejected) {
  ptp::PControl<double> p;
  EXPECT_EQ(p.set_params({.kp = 1e9}), ptp::Status::invalid_parameter);
  EXPECT_STREQ(p.last_error().field, "kp");
  EXPECT_EQ(p.set_params({.kp = ptp::max_coefficient}), ptp::Status::ok);
  ptp::SlidingMode<double> smc;
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 1e9}),
            ptp::Status::invalid_parameter);
  EXPECT_STREQ(smc.last_error().field, "f_max");
}

// A parameter the scalar type cannot hold is out_of_range, not silently saturated.
TEST(Params, FixedPointRejectsWhatItCannotHold) {
  ptp::PControl<Q16> p;
  EXPECT_EQ(p.set_params({.kp = 1e6}), ptp::Status::out_of_range);  // Q15.16 tops out at 32768
  EXPECT_STREQ(p.last_error().field, "kp");
  EXPECT_FALSE(p.ready());
  EXPECT_EQ(p.set_params({.kp = 3.2768, .output_limit = 1e5}), ptp::Status::out_of_range);
  EXPECT_STREQ(p.last_error().field, "output_limit");
  ptp::SlidingMode<Q16> smc;  // delta = 1e6 is beyond Q15.16: the field named is delta
  EXPECT_EQ(smc.set_params({.lambda_per_sample = 1.0, .delta = 1e6, .f_max = 1.0}),
            ptp::Status::out_of_range);
  EXPECT_STREQ(smc.last_error().field, "delta");
  ptp::Fir<Q15, 2, 1> fir;  // Q15 holds [-1, 1): c = {-0.5, 1.0} on the increments
  EXPECT_EQ(fir.set_params({.w = {0.5, -1.5, 1.0}}), ptp::Status::out_of_range);
  EXPECT_EQ(fir.last_error().index, 1);  // the coefficient on the increment d(k + 1)
  ptp::PControl<float> pf;               // float holds it
  EXPECT_EQ(pf.set_params({.kp = 1e6}), ptp::Status::ok);
}

// Rejected parameters change nothing.
TEST(Params, RejectedSetLeavesTheBlockAsItWas) {
  ptp::PControl<double> p;
  ASSERT_EQ(p.set_params({.kp = 2.0}), ptp::Status::ok);
  EXPECT_EQ(p.set_params({.kp = -2.0}), ptp::Status::invalid_parameter);
  EXPECT_DOUBLE_EQ(p.step(3.0), 6.0);
}

// The field list is the single description of a struct: names, units and defaults.
TEST(Params, FieldListDescribesTheStruct) {
  constexpr auto f = ptp::SlidingModeParams::fields();
  static_assert(std::tuple_size_v<decltype(f)> == 3);
  EXPECT_STREQ(std::get<0>(f).name, "lambda_per_sample");
  EXPECT_STREQ(std::get<0>(f).unit, "1/sample");
  EXPECT_STREQ(std::get<1>(f).unit, "pos");
  const ptp::SlidingModeParams defaults{};
  EXPECT_DOUBLE_EQ(defaults.*(std::get<1>(f).member), 8.0);
  EXPECT_TRUE(std::get<1>(f).lo_open);   // delta > 0
  EXPECT_FALSE(std::get<2>(f).lo_open);  // f_max >= 0
}

}  // namespace
