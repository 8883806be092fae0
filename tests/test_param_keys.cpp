// SPDX-License-Identifier: MIT
// The demos' --set keys come from the parameter structs' field lists
// (examples/common/param_keys.hpp): names, ranges and the error messages follow the code.
#include <gtest/gtest.h>

#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/sliding_mode.hpp>

#include <string>

#include "../examples/common/param_keys.hpp"
#include "param_set_helpers.hpp"

namespace {

TEST(ParamKeys, FieldNamesAreTheKeys) {
  auto ps = keys({"smc.delta = 4", "smc.f_max = 50"});
  ptp::SlidingModeParams p{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0};
  std::string err;
  ASSERT_TRUE(host::FieldKeys<ptp::SlidingModeParams>("smc").read_into(ps, p, err)) << err;
  EXPECT_EQ(p.delta, 4.0);
  EXPECT_EQ(p.f_max, 50.0);
  EXPECT_EQ(p.lambda_per_sample, 1.0);  // not given: unchanged
  EXPECT_TRUE(ps.unused().empty());
  const auto k = host::FieldKeys<ptp::SlidingModeParams>("smc").keys();
  EXPECT_EQ(k, (std::vector<std::string>{"smc.lambda_per_sample", "smc.delta", "smc.f_max"}));
}

TEST(ParamKeys, AValueTheBlockRejectsNamesTheKey) {
  auto ps = keys({"smc.delta = -1"});
  ptp::SlidingModeParams p{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0};
  std::string err;
  EXPECT_FALSE(host::FieldKeys<ptp::SlidingModeParams>("smc").read_into(ps, p, err));
  EXPECT_NE(err.find("smc.delta"), std::string::npos) << err;
  EXPECT_NE(err.find("invalid_parameter"), std::string::npos) << err;
}

TEST(ParamKeys, OwnedFieldsAndArraysAreNotKeys) {
  auto ps = keys({"ilc.k = 2", "ilc.sample_rate_hz = 10", "ilc.tau_samples = 3", "ilc.periodic = true"});
  ptp::IlcParams p{.k = 1.0, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1000.0};
  std::string err;
  host::FieldKeys<ptp::IlcParams> r("ilc", {"k", "sample_rate_hz"});
  ASSERT_TRUE(r.read_into(ps, p, err)) << err;
  EXPECT_EQ(p.k, 1.0);
  EXPECT_EQ(p.sample_rate_hz, 1000.0);
  EXPECT_EQ(p.tau_samples, 3u);
  EXPECT_TRUE(p.periodic);
  EXPECT_EQ(ps.unused().size(), 2u);  // ilc.k and ilc.sample_rate_hz are reported as unknown
  EXPECT_EQ(r.given(), (std::vector<std::string>{"ilc.tau_samples", "ilc.periodic"}));
}

TEST(ParamKeys, IntegerAndFlagValuesAreChecked) {
  ptp::IlcParams p{};
  std::string err;
  auto wide = keys({"ilc.divergence_cycles = 300"});  // a uint8_t field: no silent wrap to 44
  EXPECT_FALSE(host::FieldKeys<ptp::IlcParams>("ilc").read_into(wide, p, err));
  EXPECT_NE(err.find("255"), std::string::npos) << err;
  auto flag = keys({"ilc.periodic = maybe"});
  EXPECT_FALSE(host::FieldKeys<ptp::IlcParams>("ilc").read_into(flag, p, err));
  EXPECT_EQ(p.divergence_cycles, ptp::IlcParams{}.divergence_cycles);  // refused: unchanged
}

}  // namespace
