// SPDX-License-Identifier: MIT
// The machine description (examples/common/machine.hpp, docs/machine.md): one key = value file
// for the plant, the loop rate and the sensors; contradictions name both keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "../examples/common/machine.hpp"
#include "param_set_helpers.hpp"

namespace {

TEST(Machine, LoopRateAndAgreeingPeriod) {
  auto ps = keys({"loop.rate_hz = 10000", "plant.period_s = 1e-4"});
  double hz = 0;
  std::string err;
  ASSERT_TRUE(host::read_loop_rate(ps, 5000.0, hz, err)) << err;
  EXPECT_EQ(hz, 10000.0);
  EXPECT_TRUE(ps.unused().empty());
  auto none = keys({});
  ASSERT_TRUE(host::read_loop_rate(none, 5000.0, hz, err));
  EXPECT_EQ(hz, 5000.0);  // the demo's default
}

TEST(Machine, AContradictionNamesBothKeys) {
  host::ParamSet ps;
  std::string err;
  ASSERT_TRUE(ps.parse_line("loop.rate_hz = 10000", "machine.cfg:3", err));
  ASSERT_TRUE(ps.parse_line("plant.period_s = 2e-4", "machine.cfg:7", err));
  double hz = 0;
  ASSERT_FALSE(host::read_loop_rate(ps, 5000.0, hz, err));
  EXPECT_NE(err.find("plant.period_s"), std::string::npos) << err;
  EXPECT_NE(err.find("machine.cfg:7"), std::string::npos) << err;
  EXPECT_NE(err.find("loop.rate_hz"), std::string::npos) << err;
  EXPECT_NE(err.find("machine.cfg:3"), std::string::npos) << err;
  auto bad = keys({"loop.rate_hz = -5"});
  EXPECT_FALSE(host::read_loop_rate(bad, 5000.0, hz, err));
}

TEST(Machine, BothAxesThenOneAxis) {
  auto ps = keys({"plant.table_mass = 20", "plant.y.table_mass = 4", "plant.stiffness = 2e7",
                  "plant.laser.resolution = 5e-9"});
  auto x = ptp::sim::BallScrewParams::x_axis(), y = ptp::sim::BallScrewParams::y_axis();
  std::string err;
  ASSERT_TRUE(host::read_ball_screw(ps, "plant.", x, err)) << err;
  ASSERT_TRUE(host::read_ball_screw(ps, "plant.", y, err)) << err;
  ASSERT_TRUE(host::read_ball_screw(ps, "plant.x.", x, err)) << err;
  ASSERT_TRUE(host::read_ball_screw(ps, "plant.y.", y, err)) << err;
  EXPECT_EQ(x.table_mass, 20.0);
  EXPECT_EQ(y.table_mass, 4.0);
  EXPECT_EQ(x.stiffness, 2e7);
  EXPECT_EQ(y.stiffness, 2e7);
  EXPECT_DOUBLE_EQ(x.laser.resolution, 5e-9);
  EXPECT_TRUE(ps.unused().empty());
}

// Friction keys keep the model: a Coulomb torque of a LuGre axis keeps its pre-sliding distance
// (sigma0 follows), and a pre-sliding distance changes only sigma0.
TEST(Machine, FrictionKeysKeepTheModel) {
  auto ps = keys({"plant.coulomb_Nm = 0.18"});
  auto x = ptp::sim::BallScrewParams::x_axis();
  const auto x0 = x;
  std::string err;
  ASSERT_TRUE(host::read_ball_screw(ps, "plant.", x, err)) << err;
  EXPECT_EQ(x.friction.model, ptp::sim::FrictionModel::lugre);
  EXPECT_DOUBLE_EQ(x.friction.coulomb, 0.18);
  EXPECT_NEAR(x.pre_sliding(), x0.pre_sliding(), 1e-15);
  EXPECT_NEAR(x0.pre_sliding(), 0.1e-6, 1e-15);  // Table 1's 0.1 um, recovered from sigma0
  auto pre = keys({"plant.pre_sliding_um = 0.2"});
  auto x2 = x0;
  ASSERT_TRUE(host::read_ball_screw(pre, "plant.", x2, err)) << err;
  EXPECT_NEAR(x2.friction.sigma0, x0.friction.sigma0 / 2, 1e-9 * x0.friction.sigma0);
}

TEST(Machine, RejectedValuesSayWhich) {
  std::string err;
  auto neg = keys({"plant.x.table_mass = -1"});
  auto x = ptp::sim::BallScrewParams::x_axis();
  EXPECT_FALSE(host::read_ball_screw(neg, "plant.x.", x, err));
  EXPECT_NE(err.find("plant.x.table_mass"), std::string::npos) << err;
  auto text = keys({"plant.inertia = heavy"});
  EXPECT_FALSE(host::read_ball_screw(text, "plant.", x, err));
  EXPECT_NE(err.find("plant.inertia"), std::string::npos) << err;
  auto pre = keys({"plant.pre_sliding_um = 0"});
  EXPECT_FALSE(host::read_ball_screw(pre, "plant.", x, err));
  auto laser = keys({"plant.y.laser.noise_std = -1e-9"});  // a nested struct's field, by its key
  EXPECT_FALSE(host::read_ball_screw(laser, "plant.y.", x, err));
  EXPECT_NE(err.find("plant.y.laser.noise_std"), std::string::npos) << err;
}

// Paper 1's plant keys are the field names of LinearStageParams and of the structs it holds.
TEST(Machine, LinearStageKeysAreTheFieldNames) {
  auto ps = keys({"plant.mass = 9.5", "plant.delay_samples = 2", "plant.friction.coulomb = 6",
                  "plant.disturbance.random_std = 0", "plant.encoder.resolution = 1e-7"});
  ptp::sim::LinearStageParams p;
  std::string err;
  ASSERT_TRUE(host::read_linear_stage(ps, p, err)) << err;
  EXPECT_EQ(p.mass, 9.5);
  EXPECT_EQ(p.delay_samples, 2);
  EXPECT_EQ(p.friction.coulomb, 6.0);
  EXPECT_EQ(p.friction.breakaway, 10.0);  // unchanged: the default
  EXPECT_EQ(p.disturbance.random_std, 0.0);
  EXPECT_EQ(p.encoder.resolution, 1e-7);
  EXPECT_TRUE(ps.unused().empty());
  const auto k = host::linear_stage_keys();
  for (const char* name :
       {"mass", "lowpass_hz", "friction.model", "disturbance.cogging_amplitude", "encoder.seed"})
    EXPECT_NE(std::find(k.begin(), k.end(), name), k.end()) << name;
  EXPECT_EQ(std::find(k.begin(), k.end(), "period"), k.end());  // from loop.rate_hz

  auto bad = keys({"plant.friction.breakaway = 2"});  // below the Coulomb level
  ptp::sim::LinearStageParams q;
  EXPECT_FALSE(host::read_linear_stage(bad, q, err));
  EXPECT_NE(err.find("plant.friction.breakaway"), std::string::npos) << err;
  EXPECT_NE(err.find("inconsistent"), std::string::npos) << err;
  EXPECT_EQ(q.friction.breakaway, 10.0) << "a refused key changes nothing the caller keeps";
  auto model = keys({"plant.friction.model = 9"});
  EXPECT_FALSE(host::read_linear_stage(model, q, err));
  EXPECT_NE(err.find("plant.friction.model"), std::string::npos) << err;
}

}  // namespace
