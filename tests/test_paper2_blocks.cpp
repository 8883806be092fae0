// Paper 2 blocks and design helpers, for float, double and Q15.16.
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
template <class T>
class Paper2Blocks : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(Paper2Blocks, Types);

using ptp::test::d;
using ptp::test::t;
template <class T>
double tol(double scale = 1.0) {
  return ptp::test::tol<T>(scale, 8.0);
}

ptp::NctTableParams<5> small_nct() {
  ptp::NctTableParams<5> p;
  p.spacing = 2.0;
  p.rate = {0.0, 1.0, 1.5, 1.8, 2.0};
  p.alpha = 0.5;
  return p;
}

TYPED_TEST(Paper2Blocks, NctLookupInterpolatesSymmetricallyAndSaturates) {
  using T = TypeParam;
  ptp::NctTable<T, 5> nct;
  EXPECT_FALSE(nct.ready());
  auto bad = small_nct();
  bad.rate[2] = 0.5;  // not monotone
  EXPECT_EQ(nct.set_params(bad), ptp::Status::invalid_parameter);
  bad = small_nct();
  bad.rate[0] = 0.1;  // must pass through the origin
  EXPECT_EQ(nct.set_params(bad), ptp::Status::invalid_parameter);
  bad = small_nct();
  bad.spacing = 0;
  EXPECT_EQ(nct.set_params(bad), ptp::Status::invalid_parameter);
  EXPECT_FALSE(nct.ready());
  ASSERT_EQ(nct.set_params(small_nct()), ptp::Status::ok);
  EXPECT_NEAR(d(nct.rate(t<T>(1.0))), -0.5, tol<T>());    // linear part: slope -alpha
  EXPECT_NEAR(d(nct.rate(t<T>(3.0))), -1.25, tol<T>());   // between 1.0 and 1.5
  EXPECT_NEAR(d(nct.rate(t<T>(-3.0))), 1.25, tol<T>());   // odd symmetry
  EXPECT_NEAR(d(nct.rate(t<T>(8.0))), -2.0, tol<T>());    // last point
  EXPECT_NEAR(d(nct.rate(t<T>(500.0))), -2.0, tol<T>());  // beyond: holds the top speed
  EXPECT_EQ(d(nct.rate(T{})), 0.0);
  // monotone: |rate| never decreases with |e|
  double prev = 0;
  for (double e = 0; e < 12; e += 0.01) {
    const double r = -d(nct.rate(t<T>(e)));
    EXPECT_GE(r + tol<T>(), prev) << e;
    EXPECT_NEAR(d(nct.rate(t<T>(-e))), r, tol<T>());
    prev = r;
  }
}

TYPED_TEST(Paper2Blocks, PiFreezeRuleOfEq1) {
  using T = TypeParam;
  ptp::PiFreeze<T> pi;
  EXPECT_EQ(pi.set_params({.kp = 1.0, .ki_per_s = 1.0, .output_limit = 0.0, .sample_rate_hz = 1.0}),
            ptp::Status::invalid_parameter);  // no limit
  EXPECT_EQ(pi.set_params({.kp = 0.0, .ki_per_s = 0.0, .output_limit = 1.0, .sample_rate_hz = 1.0}),
            ptp::Status::invalid_parameter);  // no gain
  ASSERT_EQ(pi.set_params({.kp = 1.0, .ki_per_s = 0.5, .output_limit = 2.0, .sample_rate_hz = 10.0}),
            ptp::Status::ok);
  // unsaturated: integrates x dt (KI / f_s = 0.05 per sample)
  EXPECT_NEAR(d(pi.step(t<T>(1.0))), 1.0, tol<T>());  // u0 = 1, ui = 0 (before this sample's integration)
  EXPECT_NEAR(d(pi.integral_output()), 0.05, tol<T>());
  EXPECT_FALSE(pi.frozen());
  // saturated with x ui >= 0: frozen (eq. 1)
  for (int k = 0; k < 5; ++k) (void)pi.step(t<T>(10.0));
  EXPECT_TRUE(pi.frozen());
  const double held = d(pi.integral_output());
  EXPECT_NEAR(d(pi.step(t<T>(10.0))), 2.0, tol<T>());    // output at the limit
  EXPECT_NEAR(d(pi.integral_output()), held, tol<T>());  // not wound up
  // saturated but x ui < 0: integrates (unwinds)
  (void)pi.step(t<T>(-10.0));
  EXPECT_FALSE(pi.frozen());
  EXPECT_NEAR(d(pi.integral_output()), held - 0.5, tol<T>(10));
  pi.reset();
  EXPECT_EQ(pi.integral(), T{});
}

TYPED_TEST(Paper2Blocks, PidAntiWindupByHand) {
  using T = TypeParam;
  ptp::PidAntiWindup<T> pid;
  EXPECT_EQ(pid.set_params({.kp = -1, .output_limit = 1, .sample_rate_hz = 1}),
            ptp::Status::invalid_parameter);
  ASSERT_EQ(
      pid.set_params({.kp = 2.0, .ki_per_s = 1.0, .kd = 0.5, .output_limit = 10.0, .sample_rate_hz = 10.0}),
      ptp::Status::ok);
  EXPECT_NEAR(d(pid.step(t<T>(1.0), t<T>(2.0))), 2.0 - 1.0, tol<T>());  // KP e - KD v, integral 0 -> 0.1
  EXPECT_NEAR(d(pid.step(t<T>(1.0), t<T>(0.0))), 2.0 + 0.1, tol<T>());
  for (int k = 0; k < 50; ++k) (void)pid.step(t<T>(20.0), T{});  // saturated: integral held
  const double i = d(pid.integral());
  (void)pid.step(t<T>(20.0), T{});
  EXPECT_NEAR(d(pid.integral()), i, tol<T>());
}

// eq. 6 against its own discretisation and the continuous prototype
TYPED_TEST(Paper2Blocks, NotchFrequencyResponse) {
  using T = TypeParam;
  const double fs = 5000, fn = 255, zeta = 1.0;
  ptp::ConditionalNotch<T> n;
  ASSERT_EQ(n.set_params({.freq_hz = fn,
                          .zeta = zeta,
                          .sample_rate_hz = fs,
                          .d_micro = 1e4,
                          .hysteresis = 0.0,
                          .require_rest = false,
                          .rest_rate = 0.0,
                          .fade_samples = 0,
                          .dwell_samples = 0}),
            ptp::Status::ok);  // always on
  const auto gain = [&](double f) {
    n.reset();
    double s = 0, c = 0;
    const int N = static_cast<int>(fs);  // 1 s, then 1 s measured
    for (int k = 0; k < 2 * N; ++k) {
      const double w = 2 * 3.141592653589793 * f * k / fs;
      const double y = d(n.step(t<T>(100.0 * std::sin(w)), T{}, T{}));
      if (k >= N) {
        s += y * std::sin(w);
        c += y * std::cos(w);
      }
    }
    return 2 * std::hypot(s, c) / N / 100.0;
  };
  EXPECT_LT(gain(fn), 0.01);  // the notch lands on w_notch (pre-warped)
  for (double f : {5.0, 30.0, 1500.0}) {
    const std::complex<double> s(0, 2 * 3.141592653589793 * f), w(2 * 3.141592653589793 * fn, 0);
    const double eq6 = std::abs((s * s + w * w) / (s * s + 2 * zeta * w * s + w * w));
    EXPECT_NEAR(gain(f), eq6, f < 100 ? 0.01 : 0.1) << f;  // Tustin warps high frequencies a little
  }
  EXPECT_NEAR(gain(5.0), 1.0, 0.01);  // unity far below
  EXPECT_EQ(n.set_params({.freq_hz = 3000,
                          .zeta = 1,
                          .sample_rate_hz = fs,
                          .d_micro = 1,
                          .hysteresis = 0,
                          .require_rest = false,
                          .rest_rate = 0,
                          .fade_samples = 0,
                          .dwell_samples = 0}),
            ptp::Status::inconsistent);  // above Nyquist
}

TYPED_TEST(Paper2Blocks, NotchSwitchesBumplesslyWithHysteresisRestGateAndDwell) {
  using T = TypeParam;
  ptp::ConditionalNotch<T> n;
  ASSERT_EQ(n.set_params({.freq_hz = 255,
                          .zeta = 1.0,
                          .sample_rate_hz = 5000,
                          .d_micro = 1.0,
                          .hysteresis = 0.5,
                          .require_rest = true,
                          .rest_rate = 0.01,
                          .fade_samples = 16,
                          .dwell_samples = 5}),
            ptp::Status::ok);
  // a command with a 255 Hz ripple on a constant level
  const auto cmd = [](int k) { return 2.0 + 0.3 * std::sin(2 * 3.141592653589793 * 255 * k / 5000.0); };
  double prev = cmd(0), worst_jump = 0, ripple_jump = 0;
  int k = 0;
  bool seen_on = false, seen_off = false;
  const auto run = [&](double e, double ref_rate, int samples) {
    for (int i = 0; i < samples; ++i, ++k) {
      const bool was = n.active();
      const double y = d(n.step(t<T>(cmd(k)), t<T>(e), t<T>(ref_rate)));
      const double jump = std::fabs(y - prev);
      ripple_jump = std::max(ripple_jump, std::fabs(cmd(k) - cmd(k - 1)));
      if (was != n.active()) {
        worst_jump = std::max(worst_jump, jump);
        (n.active() ? seen_on : seen_off) = true;
      }
      prev = y;
    }
  };
  run(5.0, 0.0, 200);  // outside d_micro: off
  EXPECT_FALSE(n.active());
  run(0.5, 0.0, 3);  // inside, but the dwell (5 samples) has not passed
  EXPECT_FALSE(n.active());
  run(0.5, 0.0, 400);  // on
  EXPECT_TRUE(n.active());
  run(1.3, 0.0, 50);  // inside the hysteresis band (off only above 1.5): stays on
  EXPECT_TRUE(n.active());
  run(0.5, 0.5, 1);  // the reference moves: off (fading)
  EXPECT_FALSE(n.active());
  run(0.5, 0.5, 100);
  run(0.5, 0.0, 400);
  run(2.0, 0.0, 100);  // outside: off
  EXPECT_FALSE(n.active());
  EXPECT_TRUE(seen_on);
  EXPECT_TRUE(seen_off);
  // no kick: a switch moves the output no more than the command itself moves per sample
  EXPECT_LE(worst_jump, ripple_jump + 0.05);
}

TYPED_TEST(Paper2Blocks, NctfVariantsAndComposition) {
  using T = TypeParam;
  ptp::NctfControllerParams<5> p;
  p.nct = small_nct();
  p.pi = {.kp = 2.0, .ki_per_s = 0.0, .output_limit = 100.0, .sample_rate_hz = 5000.0};
  ptp::NctfController<T, 5, ptp::nctf::ContinuousMotion> cm;
  ptp::NctfController<T, 5, ptp::nctf::Conventional> cv;
  auto bad = p;
  bad.pi.output_limit = -1;
  EXPECT_EQ(cm.set_params(bad), ptp::Status::invalid_parameter);
  EXPECT_FALSE(cm.ready());
  ASSERT_EQ(cm.set_params(p), ptp::Status::ok);
  ASSERT_EQ(cv.set_params(p), ptp::Status::ok);
  // e = 3 -> NCT rate -1.25; velocity 0.5: conventional u_p = -0.5 + 1.25 = 0.75 -> u = 1.5
  EXPECT_NEAR(d(cv.step(t<T>(3.0), t<T>(0.4), T{}, t<T>(0.5))), 1.5, tol<T>(2));
  // CM adds the reference rate: u_p = 0.4 - 0.5 + 1.25 = 1.15 -> 2.3
  EXPECT_NEAR(d(cm.step(t<T>(3.0), t<T>(0.4), T{}, t<T>(0.5))), 2.3, tol<T>(2));
  // with the reference at rest they are the same law (paper: identical for PTP positioning)
  EXPECT_NEAR(d(cm.step(t<T>(3.0), T{}, T{}, t<T>(0.5))), d(cv.step(t<T>(3.0), T{}, T{}, t<T>(0.5))),
              tol<T>());
  auto pn = p;
  pn.use_notch = true;
  pn.notch = {.freq_hz = 255,
              .zeta = 1.0,
              .sample_rate_hz = p.pi.sample_rate_hz,
              .d_micro = 10.0,
              .hysteresis = 0.5,
              .require_rest = true,
              .rest_rate = 0.5,
              .fade_samples = 16,
              .dwell_samples = 3};
  ptp::NctfController<T, 5, ptp::nctf::ContinuousMotion> with_notch;
  ASSERT_EQ(with_notch.set_params(pn), ptp::Status::ok);
  ptp::PidAntiWindup<T> pid;
  ASSERT_EQ(
      pid.set_params({.kp = 1.0, .ki_per_s = 0.1, .kd = 0.1, .output_limit = 5.0, .sample_rate_hz = 10.0}),
      ptp::Status::ok);
  const auto n = ptp::test::count_allocations([&] {
    for (int k = 0; k < 1000; ++k) {
      (void)cm.step(t<T>(k * 0.01), t<T>(0.1), t<T>(k * 0.009), t<T>(0.09));
      (void)with_notch.step(t<T>(1.0), T{}, t<T>(1.0 - 0.001 * (k % 7)), T{});
      (void)pid.step(t<T>(0.01 * (k % 5)), t<T>(0.1));
    }
    cm.reset();
    with_notch.reset();
    pid.reset();
  });
  EXPECT_EQ(n, 0u);
}

// ---------------------------------------------------------------------------------------------
// Design procedure helpers on synthetic data with known answers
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
