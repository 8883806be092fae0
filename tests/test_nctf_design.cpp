// NctfDesign: tests for float, double and Q15.16.
#include <ptp/conditional_notch.hpp>
#include <ptp/design/nctf_design.hpp>
#include <ptp/nct_table.hpp>
#include <ptp/nctf_controller.hpp>
#include <ptp/pi_freeze.hpp>
#include <ptp/pid_anti_windup.hpp>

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

}  // namespace
