// SPDX-License-Identifier: MIT
// Host plants against closed-form results, friction behaviour, sensors, determinism, no heap.
#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "alloc_guard.hpp"

namespace {

using namespace ptp::sim;

// A linear stage reduced to a mass-damper behind a proportional velocity drive:
// m dv/dt + b v = kv (u - v), no friction, no filter, no delay, no disturbances.
LinearStageParams bare_stage(int substeps) {
  LinearStageParams p;
  p.substeps = substeps;
  p.delay_samples = 0;
  p.kvi = 0.0;
  p.lowpass_hz = 0.0;
  p.force_limit = 1e9;
  p.friction = FrictionParams{.model = FrictionModel::none};
  p.disturbance = DisturbanceParams{};
  p.encoder = SensorParams{};
  return p;
}

// Exact response of the mass-damper to a velocity command held over each period.
struct ExactFirstOrder {
  double tau, gain, x = 0, v = 0;
  void step(double u, double T) {
    const double vss = gain * u, e = std::exp(-T / tau);
    x += vss * T + (v - vss) * tau * (1 - e);
    v = vss + (v - vss) * e;
  }
};

// Final position after 60 periods (step or ramp of the velocity command) and the exact value.
struct Run {
  double sim, exact, travel;
};
Run final_position(int substeps, bool ramp) {
  const auto p = bare_stage(substeps);
  LinearStage st;
  EXPECT_EQ(st.set_params(p), ptp::Status::ok);
  ExactFirstOrder ex{p.mass / (p.kv + p.damping), p.kv / (p.kv + p.damping)};
  for (int k = 0; k < 60; ++k) {
    const double u = ramp ? 0.01 * k : 0.2;  // m/s
    st.step(u);
    ex.step(u, p.period);
  }
  return {st.position(), ex.x, ex.x};
}

// The only error left is the integrator's first-order discretisation error: it halves with the
// step, and Richardson extrapolation (2 x(dt/2) - x(dt)) removes nearly all of it.
void expect_first_order_convergence(bool ramp) {
  const Run a = final_position(50, ramp), b = final_position(100, ramp);
  const double e1 = a.sim - a.exact, e2 = b.sim - b.exact;
  EXPECT_LT(std::fabs(e2), 1e-3 * b.travel);  // already < 0.1 % of the travel
  EXPECT_NEAR(e1 / e2, 2.0, 0.05);
  EXPECT_LT(std::fabs(2 * b.sim - a.sim - a.exact), 0.02 * std::fabs(e2));
}

TEST(LinearStage, MassDamperStepMatchesClosedForm) { expect_first_order_convergence(false); }
TEST(LinearStage, MassDamperRampMatchesClosedForm) { expect_first_order_convergence(true); }

// A plant the integration cannot follow is refused when set (a demo's plant.mass = 1e-300 printed
// figures near 1e300 um): the drive's velocity pole (kv + b) / m within one substep.
TEST(LinearStage, RefusesWhatTheModelCannotSimulate) {
  LinearStage st;
  auto p = st.params();
  p.mass = 1e-300;
  EXPECT_EQ(st.set_params(p), ptp::Status::out_of_range);
  EXPECT_EQ(st.params().mass, 7.9);
  p.mass = 0.4;  // (4000 + 87) N s/m * 1e-3 s / 20 / 0.4 kg = 0.51
  EXPECT_EQ(st.set_params(p), ptp::Status::ok);
  p.mass = 0.1;  // 2.04: one substep no longer resolves it
  EXPECT_EQ(st.set_params(p), ptp::Status::out_of_range);
  p.substeps = 50;  // 0.82: a finer integration does
  EXPECT_EQ(st.set_params(p), ptp::Status::ok);
}

TEST(LinearStage, ComputationDelayShiftsResponseByOneSample) {
  auto p = bare_stage(20);
  LinearStage a, b;
  ASSERT_EQ(a.set_params(p), ptp::Status::ok);
  p.delay_samples = 1;
  ASSERT_EQ(b.set_params(p), ptp::Status::ok);
  std::vector<double> xa, xb;
  for (int k = 0; k < 20; ++k) {
    xa.push_back(a.step(k >= 3 ? 0.1 : 0.0));
    xb.push_back(b.step(k >= 3 ? 0.1 : 0.0));
  }
  for (int k = 1; k < 20; ++k)
    EXPECT_DOUBLE_EQ(xb[static_cast<unsigned>(k)], xa[static_cast<unsigned>(k - 1)]);
}

TEST(LinearStage, ForceLimitHolds) {
  LinearStage st;
  double peak = 0;
  for (int k = 0; k < 50; ++k) {
    st.step(10.0);  // absurd velocity demand
    peak = std::max(peak, std::fabs(st.force()));
  }
  EXPECT_LE(peak, st.params().force_limit);
  EXPECT_EQ(peak, st.params().force_limit);
}

// The plants' parameters are checked by their field lists, as the blocks' are: the error names the
// struct and the field, in the nested friction, disturbance and sensor too.
TEST(SimParams, AnErrorNamesTheStructAndTheField) {
  const auto named = [](const ptp::ErrorInfo& e, ptp::Status s, const char* where, const char* field) {
    return e.status == s && std::string(e.where) == where && std::string(e.field) == field;
  };
  LinearStageParams p;
  EXPECT_TRUE(ptp::is_ok(p.check().status));
  p.lowpass_hz = -1;
  EXPECT_TRUE(named(p.check(), ptp::Status::invalid_parameter, "LinearStage", "lowpass_hz"));
  p = LinearStageParams{};
  p.kvi = std::nan("");
  EXPECT_TRUE(named(p.check(), ptp::Status::not_finite, "LinearStage", "kvi"));
  p = LinearStageParams{};
  p.mass = 1e-6;  // the drive's pole beyond one substep: the model cannot simulate it
  EXPECT_TRUE(named(p.check(), ptp::Status::out_of_range, "LinearStage", "mass"));
  p = LinearStageParams{};
  p.friction.breakaway = 1.0;  // below coulomb
  EXPECT_TRUE(named(p.check(), ptp::Status::inconsistent, "Friction", "breakaway"));
  p = LinearStageParams{};
  p.disturbance.ripple = 1.0;
  EXPECT_TRUE(named(p.check(), ptp::Status::invalid_parameter, "Disturbance", "ripple"));
  p = LinearStageParams{};
  p.encoder.noise_std = -1e-9;
  EXPECT_TRUE(named(p.check(), ptp::Status::invalid_parameter, "Sensor", "noise_std"));
  p = LinearStageParams{};
  p.friction.model = static_cast<FrictionModel>(7);  // no such model
  EXPECT_TRUE(named(p.check(), ptp::Status::invalid_parameter, "Friction", "model"));

  BallScrewParams b = BallScrewParams::x_axis();
  EXPECT_TRUE(ptp::is_ok(b.check().status));
  b.stiffness *= 1e6;
  EXPECT_TRUE(named(b.check(), ptp::Status::out_of_range, "BallScrew", "stiffness"));
  b = BallScrewParams::x_axis();
  b.friction.sigma0 = 0.0;  // LuGre without bristles
  EXPECT_TRUE(named(b.check(), ptp::Status::invalid_parameter, "Friction", "sigma0"));
  b = BallScrewParams::x_axis();
  b.laser.resolution = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(named(b.check(), ptp::Status::not_finite, "Sensor", "resolution"));
  b = BallScrewParams::x_axis();
  b.delay_samples = 4;
  EXPECT_TRUE(named(b.check(), ptp::Status::invalid_parameter, "BallScrew", "delay_samples"));
}

TEST(LinearStage, RejectsBadParamsAndKeepsOld) {
  LinearStage st;
  auto p = st.params();
  p.mass = -1;
  EXPECT_EQ(st.set_params(p), ptp::Status::invalid_parameter);
  EXPECT_EQ(st.params().mass, 7.9);
  p = st.params();
  p.substeps = 0;
  EXPECT_EQ(st.set_params(p), ptp::Status::invalid_parameter);
  p = st.params();
  p.friction.breakaway = 1.0;  // below coulomb
  EXPECT_EQ(st.set_params(p), ptp::Status::inconsistent);
  EXPECT_EQ(st.step(std::nan("")), st.measured());  // NaN command treated as 0, state stays finite
  EXPECT_TRUE(std::isfinite(st.position()));
}

// ---------------------------------------------------------------------------------------------
// Two-mass model: ringing frequency and damping of the nut mode against the eigenvalues.
struct Mode {
  double freq_hz, zeta, natural_hz = 0;  // damped frequency, damping ratio, undamped frequency
};
// Roots of s [J M s^3 + (Csd M + (J + r^2 M) Cn) s^2 + ((J + r^2 M) Kn + Csd Cn) s + Csd Kn]:
// det of the Laplace-domain equations of ball_screw.hpp (see the derivation in docs/simulation.md).
Mode eigen_mode(const BallScrewParams& p) {
  const double r = p.screw_radius(), J = p.inertia, M = p.table_mass;
  const double a3 = J * M, a2 = p.motor_viscous * M + (J + r * r * M) * p.nut_damping;
  const double a1 = (J + r * r * M) * p.stiffness + p.motor_viscous * p.nut_damping,
               a0 = p.motor_viscous * p.stiffness;
  // real root by Newton from 0 (it is small and negative), then deflate to a quadratic
  double s = 0;
  for (int i = 0; i < 200; ++i) s -= (((a3 * s + a2) * s + a1) * s + a0) / ((3 * a3 * s + 2 * a2) * s + a1);
  const double b2 = a3, b1 = a2 + a3 * s, b0 = a1 + b1 * s;  // synthetic division
  const double re = -b1 / (2 * b2), im = std::sqrt(b0 / b2 - re * re);
  const double wn = std::hypot(re, im);
  return {im / (2 * 3.141592653589793), -re / wn, wn / (2 * 3.141592653589793)};
}

Mode simulated_mode(BallScrewParams p) {
  p.friction = FrictionParams{.model = FrictionModel::none};
  p.delay_samples = 0;
  p.substeps = 40;
  p.laser = SensorParams{};
  p.encoder_counts_per_rev = 0;
  BallScrew b;
  EXPECT_EQ(b.set_params(p), ptp::Status::ok);
  b.step(1.0);  // a short current pulse excites the nut mode
  std::vector<double> d;
  const double r = p.screw_radius();
  for (int k = 0; k < 400; ++k) {
    b.step(0.0);
    d.push_back(b.table_position() - r * b.motor_angle());  // nut deflection
  }
  // the deflection settles to a small static offset (viscous drag): remove its final value
  const double off = d.back();
  std::vector<double> zc, peaks;
  for (std::size_t k = 1; k + 1 < d.size(); ++k) {
    const double a = d[k] - off, b1 = d[k + 1] - off;
    if (a < 0 && b1 >= 0) zc.push_back(static_cast<double>(k) + a / (a - b1));
    if (d[k] - off > d[k - 1] - off && d[k] - off >= d[k + 1] - off && d[k] - off > 0)
      peaks.push_back(d[k] - off);
  }
  EXPECT_GE(zc.size(), 4u);
  const double period = (zc.back() - zc.front()) / static_cast<double>(zc.size() - 1) * p.period;
  // log decrement over the first two positive peaks
  EXPECT_GE(peaks.size(), 2u);
  const double delta = std::log(peaks[0] / peaks[1]);
  return {1.0 / period, delta / std::sqrt(4 * 3.141592653589793 * 3.141592653589793 + delta * delta)};
}

TEST(BallScrew, XAxisNutModeMatchesEigenvalues) {
  const auto p = BallScrewParams::x_axis();
  const Mode e = eigen_mode(p), s = simulated_mode(p);
  EXPECT_NEAR(e.freq_hz, 255.0, 3.0);  // docs/design_notes.md: about 255 Hz on X
  EXPECT_NEAR(s.freq_hz, e.freq_hz, 0.01 * e.freq_hz);
  EXPECT_NEAR(s.zeta, e.zeta, 0.1 * e.zeta);  // lightly damped, zeta ~ 0.04
  EXPECT_LT(e.zeta, 0.06);
}

TEST(BallScrew, RefusesANutModeTheIntegrationCannotFollow) {
  BallScrew b;
  auto p = BallScrewParams::x_axis();
  p.table_mass = 1e-300;
  EXPECT_EQ(b.set_params(p), ptp::Status::out_of_range);
  p = BallScrewParams::x_axis();
  p.stiffness *= 1e6;  // a mode 1000 times higher: omega dt > 1
  EXPECT_EQ(b.set_params(p), ptp::Status::out_of_range);
  p.stiffness = BallScrewParams::x_axis().stiffness * 5.0;  // the sweep's stiffer nut still runs
  EXPECT_EQ(b.set_params(p), ptp::Status::ok);
}

TEST(BallScrew, YAxisIsSoftAndWellDamped) {
  const Mode e = eigen_mode(BallScrewParams::y_axis());
  EXPECT_NEAR(e.natural_hz, 77.0, 2.0);  // sqrt(Kn / M) / 2 pi = 76.8 Hz
  EXPECT_NEAR(e.zeta, 0.49, 0.02);       // Cn / (2 sqrt(Kn M)) = 0.49
  EXPECT_NEAR(e.freq_hz, e.natural_hz * std::sqrt(1 - e.zeta * e.zeta), 0.01);
}

TEST(BallScrew, TorqueToTableStaticGain) {
  // No friction: a constant current accelerates the whole axis at Km i / (J + M r^2) (rigid).
  auto p = BallScrewParams::y_axis();
  p.friction = FrictionParams{.model = FrictionModel::none};
  p.motor_viscous = 0;
  p.delay_samples = 0;
  BallScrew b;
  ASSERT_EQ(b.set_params(p), ptp::Status::ok);
  for (int k = 0; k < 2000; ++k) b.step(0.1);
  const double r = p.screw_radius(), t = b.time();
  const double acc = p.torque_constant * 0.1 / (p.inertia + p.table_mass * r * r) * r;  // table [m/s^2]
  EXPECT_NEAR(b.table_velocity(), acc * t, 0.01 * acc * t);
}

TEST(BallScrew, CurrentLimitHolds) {
  BallScrew b;
  b.step(100.0);
  b.step(100.0);
  EXPECT_EQ(b.current(), b.params().current_limit);
}

// ---------------------------------------------------------------------------------------------
TEST(Friction, CoulombSticksBelowBreakawayAndSlidesAbove) {
  Friction f;
  ASSERT_EQ(f.set_params({.model = FrictionModel::coulomb, .coulomb = 8.0, .breakaway = 10.0}),
            ptp::Status::ok);
  double v = 0;
  for (int k = 0; k < 10000; ++k) {
    const auto r = f.advance(v, 9.9, 7.9, 1e-4);
    v = r.v;
    ASSERT_TRUE(r.stuck);
    ASSERT_EQ(r.force, 9.9);
  }
  EXPECT_EQ(v, 0.0);
  // above breakaway: accelerates against the sliding level F_c = 8
  auto r = f.advance(0.0, 10.5, 7.9, 1e-4);
  EXPECT_FALSE(r.stuck);
  r = f.advance(r.v, 10.5, 7.9, 1e-4);
  EXPECT_NEAR(r.force, 8.0, 1e-12);
  EXPECT_NEAR(r.v, 2 * (10.5 - 8.0) / 7.9 * 1e-4, 1e-12);
  // once sliding, a force between F_c and F_s keeps it sliding (stick-slip hysteresis)
  for (int k = 0; k < 100; ++k) r = f.advance(r.v, 9.0, 7.9, 1e-4);
  EXPECT_GT(r.v, 0.0);
  // released, it stops exactly at zero and sticks
  for (int k = 0; k < 2000; ++k) r = f.advance(r.v, 0.0, 7.9, 1e-4);
  EXPECT_EQ(r.v, 0.0);
  EXPECT_TRUE(r.stuck);
}

TEST(Friction, BreakawayFoundByForceRamp) {
  Friction f;
  ASSERT_EQ(
      f.set_params(
          {.model = FrictionModel::stribeck, .coulomb = 8.0, .breakaway = 10.0, .stribeck_velocity = 0.001}),
      ptp::Status::ok);
  double v = 0, force = 0;
  while (v == 0.0 && force < 20) {
    force += 0.001;
    v = f.advance(v, force, 1.0, 1e-4).v;
  }
  EXPECT_NEAR(force, 10.0, 0.0011);
  // Stribeck curve: sliding level falls from F_s toward F_c with speed
  EXPECT_NEAR(f.g(0.0), 10.0, 1e-12);
  EXPECT_NEAR(f.g(0.001), 8.0 + 2.0 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(f.g(0.1), 8.0, 1e-9);
}

TEST(Friction, LuGrePreSlidingIsElasticBelowCoulomb) {
  const double fc = 0.09, sigma0 = 286.0, J = 1.81e-4;
  Friction f;
  ASSERT_EQ(f.set_params({.model = FrictionModel::lugre,
                          .coulomb = fc,
                          .breakaway = fc,
                          .sigma0 = sigma0,
                          .sigma1 = 2 * std::sqrt(sigma0 * J)}),
            ptp::Status::ok);
  double v = 0, th = 0;
  const double dt = 2e-5;
  for (int k = 0; k < 50000; ++k) {  // 1 s at half the Coulomb torque
    v = f.advance(v, 0.5 * fc, J, dt).v;
    th += v * dt;
  }
  // Quasi-static deflection of LuGre under F < F_c: z with sigma0 z (1 - z sigma0 / F_c)-type
  // creep is bounded below z_max = F_c / sigma0; the elastic part alone is F / sigma0.
  EXPECT_GT(th, 0.5 * fc / sigma0);
  EXPECT_LT(th, fc / sigma0);
  EXPECT_LT(std::fabs(v), 1e-6);  // no gross sliding
  // Above the Coulomb level: gross sliding
  for (int k = 0; k < 50000; ++k) {
    v = f.advance(v, 1.5 * fc, J, dt).v;
    th += v * dt;
  }
  EXPECT_GT(th, 100 * fc / sigma0);
}

TEST(Friction, InvalidParamsRejected) {
  Friction f;
  EXPECT_EQ(f.set_params({.model = FrictionModel::lugre, .coulomb = 0.1, .breakaway = 0.1}),
            ptp::Status::invalid_parameter);
  EXPECT_EQ(f.set_params({.model = FrictionModel::coulomb, .coulomb = -1}), ptp::Status::invalid_parameter);
  EXPECT_EQ(f.set_params({.model = FrictionModel::coulomb, .coulomb = std::nan("")}),
            ptp::Status::not_finite);
}

// ---------------------------------------------------------------------------------------------
TEST(Sensor, QuantisesToNearestCount) {
  EXPECT_DOUBLE_EQ(quantize(1.26e-6, 0.5e-6), 1.5e-6);
  EXPECT_DOUBLE_EQ(quantize(1.24e-6, 0.5e-6), 1.0e-6);
  EXPECT_DOUBLE_EQ(quantize(-0.26e-6, 0.5e-6), -0.5e-6);
  EXPECT_DOUBLE_EQ(quantize(3.3, 0.0), 3.3);
  Sensor s;
  ASSERT_EQ(s.set_params({.resolution = 1.24e-9}), ptp::Status::ok);
  for (double x = -1e-6; x < 1e-6; x += 3.7e-10) {
    const double m = s.measure(x);
    EXPECT_LE(std::fabs(m - x), 0.62e-9 + 1e-18);
    EXPECT_NEAR(std::remainder(m, 1.24e-9), 0.0, 1e-18);
  }
  EXPECT_EQ(s.set_params({.resolution = -1.0}), ptp::Status::invalid_parameter);
}

TEST(Sensor, NoiseIsSeededAndHasTheRightSpread) {
  Sensor a, b;
  ASSERT_EQ(a.set_params({.noise_std = 1e-6, .seed = 42}), ptp::Status::ok);
  ASSERT_EQ(b.set_params({.noise_std = 1e-6, .seed = 42}), ptp::Status::ok);
  double s2 = 0;
  for (int i = 0; i < 20000; ++i) {
    const double m = a.measure(0.0);
    ASSERT_EQ(m, b.measure(0.0));
    s2 += m * m;
  }
  EXPECT_NEAR(std::sqrt(s2 / 20000), 1e-6, 0.03e-6);
}

// ---------------------------------------------------------------------------------------------
template <class Plant, class In>
std::vector<double> run(Plant& p, In in, int n) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) out.push_back(p.step(in(k)));
  return out;
}

TEST(SimDeterminism, TwoRunsAreBitIdentical) {
  LinearStageParams lp;
  lp.encoder.noise_std = 0.2e-6;
  lp.disturbance.impulse_time = 0.05;
  lp.disturbance.impulse_force = 300;
  lp.disturbance.impulse_duration = 0.002;
  LinearStage a, b;
  ASSERT_EQ(a.set_params(lp), ptp::Status::ok);
  ASSERT_EQ(b.set_params(lp), ptp::Status::ok);
  const auto u = [](int k) { return 0.05 * std::sin(0.01 * k); };
  EXPECT_EQ(run(a, u, 500), run(b, u, 500));
  a.reset();
  const auto again = run(a, u, 500);
  b.reset();
  EXPECT_EQ(again, run(b, u, 500));

  BallScrew x1, x2;
  auto bp = BallScrewParams::x_axis();
  bp.disturbance.random_std = 0.5;
  ASSERT_EQ(x1.set_params(bp), ptp::Status::ok);
  ASSERT_EQ(x2.set_params(bp), ptp::Status::ok);
  const auto c = [](int k) { return 0.5 * std::sin(0.003 * k); };
  EXPECT_EQ(run(x1, c, 2000), run(x2, c, 2000));
}

TEST(SimNoAllocation, PlantStepsAndResets) {
  LinearStage a;
  BallScrew b;
  const auto n = ptp::test::count_allocations([&] {
    for (int k = 0; k < 1000; ++k) {
      a.step(0.01);
      b.step(0.1);
    }
    a.reset(0.001);
    b.reset(0.001);
  });
  EXPECT_EQ(n, 0u);
}

}  // namespace
