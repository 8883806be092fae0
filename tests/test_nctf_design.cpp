// SPDX-License-Identifier: MIT
// NctfDesign: tests for float, double and Q15.16.
#include <ptp/design/nctf_design.hpp>
#include <ptp/paper2/conditional_notch.hpp>
#include <ptp/paper2/nct_table.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pi_freeze.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>
#include <ptp/sim/ball_screw.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

using ptp::test::d;
using ptp::test::t;
template <class T>
double tol(double scale = 1.0) {
  return ptp::test::tol<T>(scale, 8.0);
}

TEST(NctfDesign, BuildNctFromAConstantDeceleration) {
  // free deceleration at a = 2 from v0 = 20: v(d) = sqrt(2 a d), d = distance still to go
  std::vector<double> x, v;
  const double a = 2.0, v0 = 20.0, dt = 1e-3;
  double xx = 0, vv = v0;
  while (vv > 0) {
    x.push_back(xx);
    v.push_back(vv);
    xx += vv * dt;
    vv -= a * dt;
  }
  x.push_back(xx);
  v.push_back(0.0);
  ptp::NctTableParams<64> nct;
  const double m = 1.0, spacing = 100.0 / 63;
  ASSERT_EQ(ptp::design::build_nct<64>(x.data(), v.data(), x.size(), spacing, m, nct), ptp::Status::ok);
  EXPECT_EQ(nct.alpha, m);
  for (std::size_t i = 1; i < 64; ++i) {
    const double g = spacing * static_cast<double>(i);
    const double want = std::min(m * g, std::sqrt(2 * a * std::min(g, v0 * v0 / (2 * a))));
    EXPECT_NEAR(nct.rate[i], want, 0.05) << g;
  }
  EXPECT_EQ(ptp::design::build_nct<64>(x.data(), v.data(), 1, spacing, m, nct),
            ptp::Status::invalid_parameter);
}

TEST(NctfDesign, Eq1FitRecoversKAndAlpha) {
  const double K = 40.0, alpha = 0.006, T = 0.2, u = 2.0;
  std::vector<double> v;
  for (int i = 0; i < 700; ++i) v.push_back(K * u * (1 - std::exp(-alpha * T * i)));
  const auto f = ptp::design::fit_first_order(v.data(), v.size(), T, u);
  ASSERT_EQ(f.status, ptp::Status::ok);
  EXPECT_NEAR(f.K, K, 1e-3 * K);
  EXPECT_NEAR(f.alpha, alpha, 1e-3 * alpha);
}

TEST(NctfDesign, GainsEq3AndPracticalStabilityEq5) {
  const double K = 50, alpha = 0.05;
  const auto g = ptp::design::pi_gains(K, alpha, 2.0, 3.0, 20.0);
  EXPECT_NEAR(g.kp, 2 * 2.0 * 3.0 / (alpha * K), 1e-12);
  EXPECT_NEAR(g.ki, 9.0 / (alpha * K), 1e-12);
  EXPECT_EQ(g.status, ptp::Status::ok);  // zeta 2 < 20 * 2.5 / 6
  EXPECT_EQ(ptp::design::pi_gains(K, alpha, 2.0, 30.0, 20.0).status,
            ptp::Status::inconsistent);  // eq. 5 fails
  const auto h = ptp::design::pi_gains_from_kpu(K, alpha, 2.0, 20.0, 4.0);
  EXPECT_NEAR(h.kp, 5.0, 1e-12);  // K_Pu / margin
  EXPECT_EQ(h.status, ptp::Status::ok);
}

TEST(NctfDesign, UltimateGainBisection) {
  const double kpu = ptp::design::ultimate_gain([](double kp) { return kp > 7.3; }, 0.1, 100.0, 40);
  EXPECT_NEAR(kpu, 7.3, 1e-6);
}

TEST(NctfDesign, VibrationFromANoisyDampedRing) {
  std::vector<double> s;
  for (int k = 0; k < 400; ++k) {
    const double t = k / 5000.0;
    // ring-to-quantisation ratio in the second difference ~4:1, as on the simulated X axis
    const double ring = 0.1 * std::exp(-40 * t) * std::sin(2 * 3.141592653589793 * 255 * t);
    s.push_back(std::round((0.5 * t + ring) / 0.00124) * 0.00124);  // trend + ring, quantised
  }
  std::vector<double> acc;
  for (std::size_t k = 1; k + 1 < s.size(); ++k) acc.push_back(s[k + 1] - 2 * s[k] + s[k - 1]);
  const auto v = ptp::design::vibration(acc.data(), acc.size(), 5000, 10);
  ASSERT_EQ(v.status, ptp::Status::ok);
  EXPECT_NEAR(v.freq_hz, 255.0, 5.0);
}

// Step IV, robust: a damped ring on a cubic trend with a step-like onset, quantised to the laser's
// counts: both estimators find it, they agree, and the spectral one is within 0.5 %.
TEST(NctfDesign, EstimateModeOnATrendWithAnOnset) {
  std::vector<double> s;
  for (int k = 0; k < 300; ++k) {
    const double t = k / 5000.0;
    const double trend = -0.1 + 2.0 * t - 30.0 * t * t;  // um: static deflection, then decaying
    const double ring = 0.03 * std::exp(-60 * t) * std::cos(2 * 3.141592653589793 * 212.0 * t);
    s.push_back(std::round((k == 0 ? 0.0 : trend + ring) / 0.00124) * 0.00124);
  }
  const auto m = ptp::design::estimate_mode(s.data(), s.size(), 5000, 50, 2000);
  ASSERT_EQ(m.status, ptp::Status::ok);
  EXPECT_NEAR(m.freq_hz, 212.0, 0.005 * 212.0);
  EXPECT_NEAR(m.crossings_hz, 212.0, 0.03 * 212.0);
  EXPECT_GT(m.confidence, 0.0);
  EXPECT_LE(m.confidence, 1.0);
}

// No ringing (a smooth trend and quantisation noise), a ring beyond the search band, NaN and bad
// arguments: never an ok estimate, so no notch is designed from it.
TEST(NctfDesign, EstimateModeRefusesWhatIsNotAMode) {
  std::vector<double> smooth, fast;
  for (int k = 0; k < 300; ++k) {
    const double t = k / 5000.0;
    smooth.push_back(std::round((0.5 * t + 3 * t * t) / 0.00124) * 0.00124 + 0.0001 * ((k * 7919) % 13));
    fast.push_back(0.05 * std::exp(-20 * t) * std::sin(2 * 3.141592653589793 * 1800.0 * t));
  }
  EXPECT_NE(ptp::design::estimate_mode(smooth.data(), smooth.size(), 5000, 50, 2000).status, ptp::Status::ok);
  const auto beyond = ptp::design::estimate_mode(fast.data(), fast.size(), 5000, 50, 1000);
  EXPECT_NE(beyond.status, ptp::Status::ok);
  EXPECT_EQ(beyond.freq_hz, 0.0);
  fast[100] = std::nan("");
  EXPECT_EQ(ptp::design::estimate_mode(fast.data(), fast.size(), 5000, 50, 2000).status,
            ptp::Status::not_finite);
  EXPECT_EQ(ptp::design::estimate_mode(smooth.data(), 16, 5000, 50, 2000).status,
            ptp::Status::invalid_parameter);
  EXPECT_EQ(ptp::design::estimate_mode(smooth.data(), smooth.size(), 5000, 50, 2600).status,
            ptp::Status::invalid_parameter);  // above Nyquist
}

// Issue 16's plant variants: the nut's deflection after the open-loop step (laser minus motor
// encoder) gives the nut mode within 3 % of the model's eigenvalue on every one of them, at the
// variant's own loop rate, where the second difference of the position did not (191 Hz for 210,
// 553 for 256, 2093 for 256 at 10 kHz).
TEST(NctfDesign, EstimateModeFindsTheNutModeOnPlantVariants) {
  struct Variant {
    const char* name;
    double mass, friction, stiffness, loop_hz;
  };
  for (const Variant v :
       {Variant{"nominal", 1, 1, 1, 5000}, Variant{"mass x1.5", 1.5, 1, 1, 5000},
        Variant{"mass x0.7", 0.7, 1, 1, 5000}, Variant{"friction x2", 1, 2, 1, 5000},
        Variant{"friction x0.5", 1, 0.5, 1, 5000}, Variant{"stiffness x0.5", 1, 1, 0.5, 5000},
        Variant{"10 kHz loop", 1, 1, 1, 10000}}) {
    auto p = ptp::sim::BallScrewParams::x_axis();
    p.current_limit = 6.0;
    p.table_mass *= v.mass;
    p.stiffness *= v.stiffness;
    p.set_lugre(0.090 * v.friction, 0.1e-6);
    p.period = 1.0 / v.loop_hz;
    ptp::sim::BallScrew b;
    ASSERT_EQ(b.set_params(p), ptp::Status::ok);
    std::vector<double> d;
    const auto on = static_cast<int>(std::lround(2e-3 * v.loop_hz)),
               n = static_cast<int>(std::lround(60e-3 * v.loop_hz));
    for (int k = 0; k <= on + n; ++k) {
      (void)b.step(k >= on ? 2.0 : 0.0);
      if (k > on) d.push_back((b.laser() - b.motor_position_measured()) * 1e6);
    }
    const auto m = ptp::design::estimate_mode(d.data(), d.size(), v.loop_hz, 50, 0.45 * v.loop_hz);
    ASSERT_EQ(m.status, ptp::Status::ok) << v.name;
    EXPECT_NEAR(m.freq_hz, p.nut_mode_hz(), 0.03 * p.nut_mode_hz()) << v.name;
  }
}

}  // namespace
