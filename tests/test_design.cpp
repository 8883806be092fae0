// SPDX-License-Identifier: MIT
// Design helpers: FIR least squares (eqs. 14-15), eq. 16, ILC convergence (eqs. 8a-12), FRF.
#include <ptp/design/fir_fit.hpp>
#include <ptp/design/ilc_design.hpp>
#include <ptp/sim/frf.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <vector>

#include "alloc_guard.hpp"

namespace {

using namespace ptp::design;

TEST(LeastSquares, RecoversKnownCoefficients) {
  const std::array<double, 4> w{1.5, -2.0, 0.25, 3.0};
  LeastSquares<4> ls;
  std::mt19937 g(3);
  std::normal_distribution<double> n(0, 1), noise(0, 1e-6);
  for (int k = 0; k < 500; ++k) {
    std::array<double, 4> x{n(g), n(g), n(g), n(g)};
    double v = 0;
    for (std::size_t i = 0; i < 4; ++i) v += w[i] * x[i];
    ASSERT_EQ(ls.add(x, v + noise(g)), ptp::Status::ok);
  }
  std::array<double, 4> got{};
  ASSERT_EQ(ls.solve(got), ptp::Status::ok);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(got[i], w[i], 1e-6);
  EXPECT_NEAR(ls.residual(got), 500 * 1e-12, 500 * 1e-12);
}

TEST(LeastSquares, IllConditionedIsReportedAndRidgeHelps) {
  LeastSquares<3> ls;
  std::array<double, 3> w{9, 9, 9};
  EXPECT_EQ(ls.solve(w), ptp::Status::not_ready);  // fewer rows than unknowns
  for (int k = 0; k < 50; ++k) {
    const double a = std::sin(0.1 * k);
    ASSERT_EQ(ls.add({a, 2 * a, std::cos(0.1 * k)}, a), ptp::Status::ok);  // columns 0 and 1 collinear
  }
  EXPECT_EQ(ls.solve(w), ptp::Status::ill_conditioned);
  EXPECT_EQ(w[0], 9.0);  // untouched
  ASSERT_EQ(ls.solve(w, 1e-6), ptp::Status::ok);
  EXPECT_NEAR(w[0] + 2 * w[1], 1.0, 1e-3);  // the identifiable combination
  EXPECT_EQ(ls.solve(w, -1.0), ptp::Status::invalid_parameter);
  EXPECT_EQ(ls.add({NAN, 0, 0}, 1.0), ptp::Status::not_finite);
  EXPECT_EQ(ls.rows(), 50u);
}

TEST(Eq16, ReproducesTable1AndZeroesTheSum) {
  // Table 1 of paper 1: W and the modified W^
  std::array<double, 7> w{-1.4113, 3.8634, -5.5677, -0.146, -2.0796, -0.8288, 6.1929};
  const std::array<double, 7> paper_hat{-1.4118, 3.8596, -5.5755, -0.146, -2.0807, -0.8289, 6.1833};
  ASSERT_EQ(remove_dc_gain(w), ptp::Status::ok);
  double sum = 0;
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_NEAR(w[i], paper_hat[i], 6e-4) << i;  // the paper prints 4 decimals
    sum += w[i];
  }
  EXPECT_NEAR(sum, 0.0, 1e-14);
  std::array<double, 3> z{0, 0, 0};
  EXPECT_EQ(remove_dc_gain(z), ptp::Status::invalid_parameter);
}

TEST(Lookahead, Remark8) {
  EXPECT_EQ(check_lookahead(4, 4), ptp::Status::ok);
  EXPECT_EQ(check_lookahead(3, 4), ptp::Status::inconsistent);
}

// The learning window: learning stops learn_after_s after the move settles, in whole samples at
// any loop rate; 0, or a window that reaches the cycle's end, learns the whole cycle.
TEST(IlcDesign, TheLearningWindow) {
  using ptp::design::ilc_window_samples;
  EXPECT_EQ(ilc_window_samples(38, 0.060, 1e-3, 160), 98u);
  EXPECT_EQ(ilc_window_samples(76, 0.060, 0.5e-3, 320), 196u);  // the same time at 2 kHz
  EXPECT_EQ(ilc_window_samples(38, 0.0, 1e-3, 160), 0u);        // the paper's: the whole cycle
  EXPECT_EQ(ilc_window_samples(38, 0.122, 1e-3, 160), 0u);      // reaches the cycle's end
  EXPECT_EQ(ilc_window_samples(38, 0.121, 1e-3, 160), 159u);
}

TEST(IlcDesign, Eq9IsTheExactFactorCondition) {
  std::mt19937 g(5);
  std::uniform_real_distribution<double> mag(0.001, 2.0), ph(-3.1, 3.1), f(1, 400), k(1, 400), tau(0, 0.008);
  for (int i = 0; i < 5000; ++i) {
    const FrfPoint p{f(g), mag(g), ph(g)};
    const double kp = 200, kk = k(g), ta = tau(g);
    if (std::fabs(ilc_factor(p, kp, kk, ta) - 1.0) < 1e-9) continue;
    EXPECT_EQ(ilc_converges(p, kp, kk, ta), ilc_factor(p, kp, kk, ta) < 1.0);
  }
}

TEST(IlcDesign, Eq11MinimisesTheFactorAndEq10_12AreItsHighGainLimit) {
  const FrfPoint p{30.0, 0.02, -2.0};
  const double kp = 200, tau = 0.004;
  const double k11 = optimal_learning_gain(p, kp, tau);
  const double f11 = ilc_factor(p, kp, k11, tau);
  for (double dk : {-5.0, -1.0, 1.0, 5.0}) EXPECT_LT(f11, ilc_factor(p, kp, k11 + dk, tau));
  // Kp |G| >> 1: eq. 11 -> eq. 12 and the eq. 9 bound -> eq. 10
  const FrfPoint big{30.0, 1e4, -2.0};
  EXPECT_NEAR(optimal_learning_gain(big, kp, tau), optimal_learning_gain_at(30.0, kp, tau), 1e-3);
  EXPECT_NEAR(learning_gain_bound(30.0, kp, tau), 2 * kp * std::cos(2 * 3.141592653589793 * 30 * tau), 1e-12);
  // eq. 10 band: cos(w tau) = k / (2 Kp)
  EXPECT_NEAR(learning_band_model_free(200, 200, 0.004), 1.0 / (6 * 0.004), 1e-9);  // acos(1/2) = pi/3
  EXPECT_NEAR(learning_band_model_free(200, 50, 0.004), std::acos(0.125) / (2 * 3.141592653589793 * 0.004),
              1e-9);
  // the paper's k/Kp = 0.25 with tau = 4 ms: eq. 10 allows up to ~57.5 Hz (docs/design_notes.md)
  EXPECT_NEAR(learning_band_model_free(4000, 1000, 0.004), 57.5, 0.1);
}

TEST(IlcDesign, FilteredFactorStallsAboveTheBand) {
  const FrfPoint p{300.0, 0.0005, -3.0};
  EXPECT_NEAR(ilc_factor_filtered(p, 200, 200, 0.005, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(ilc_factor_filtered(p, 200, 200, 0.005, 1.0), ilc_factor(p, 200, 200, 0.005), 1e-12);
  EXPECT_NEAR(zero_phase_gain(150, 150, 1), 0.5, 1e-12);  // -6 dB at the cut-off
  EXPECT_LT(zero_phase_gain(300, 150, 1), 0.06);
}

// The analytic stage FRF against a sine experiment on the (linear) simulated stage.
TEST(StageFrf, MatchesSimulatedSineResponse) {
  ptp::sim::LinearStageParams p;
  p.friction = ptp::sim::FrictionParams{.model = ptp::sim::FrictionModel::none};
  p.disturbance = ptp::sim::DisturbanceParams{};
  p.encoder = ptp::sim::SensorParams{};
  p.force_limit = 1e9;
  for (double f : {5.0, 20.0, 40.0, 62.5}) {  // whole numbers of samples per period
    ptp::sim::LinearStage st;
    ASSERT_EQ(st.set_params(p), ptp::Status::ok);
    // velocity command sine; the position's sine component by correlation over whole periods
    const int per = static_cast<int>(std::lround(1000.0 / f));
    const int n0 = 20 * per, n = 20 * per;
    double sc = 0, cc = 0;
    for (int k = 0; k < n0 + n; ++k) {
      const double w = 2 * 3.141592653589793 * f * k * 1e-3;
      const double x = st.step(0.01 * std::sin(w));  // x(k+1)
      if (k >= n0) {
        const double w1 = 2 * 3.141592653589793 * f * (k + 1) * 1e-3;
        sc += x * std::sin(w1);
        cc += x * std::cos(w1);
      }
    }
    const double mag = 2 * std::hypot(sc, cc) / n / 0.01, ph = std::atan2(cc, sc);
    const auto g = ptp::sim::linear_stage_frf(p, f);
    std::printf("%5.1f Hz: simulated |G| %.6g, model %.6g (%.2f %%), phase diff %.4f rad\n", f, mag,
                g.magnitude, 100 * (mag / g.magnitude - 1),
                std::remainder(ph - g.phase_rad, 2 * 3.141592653589793));
    EXPECT_NEAR(mag, g.magnitude, 0.02 * g.magnitude) << f << " Hz";
    EXPECT_NEAR(std::remainder(ph - g.phase_rad, 2 * 3.141592653589793), 0.0, 0.05) << f << " Hz";
  }
}

// choose_ilc: a first-order lag stage, G = 1 / (s (1 + s / wc)) in counts per U (an integrator
// behind a low-pass, the shape of paper 1's velocity-commanded stage).
std::vector<FrfPoint> lag_stage(double wc_hz, double gain) {
  std::vector<FrfPoint> frf;
  for (int i = 1; i < 1000; ++i) {
    const double f = 0.5 * i, w = 2 * 3.141592653589793 * f;
    const std::complex<double> s(0.0, w);
    const std::complex<double> g = gain / (s * (1.0 + s / (2 * 3.141592653589793 * wc_hz)));
    frf.push_back({f, std::abs(g), std::arg(g)});
  }
  return frf;
}
std::array<double, 160> ramp_move(double counts) {
  std::array<double, 160> r{};
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double u = std::clamp((static_cast<double>(k) - 20.0) / 15.0, 0.0, 1.0);
    r[k] = counts * u * u * u * (10 - 15 * u + 6 * u * u);  // fifth-order, rest to rest in 15 samples
  }
  return r;
}

TEST(ChooseIlc, RejectsInvalidInput) {
  const auto frf = lag_stage(30.0, 1000.0);
  const auto r = ramp_move(4000);
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(frf), 0.0, 1e-3, r, 38, {}).status,
            ptp::Status::invalid_parameter);
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 160, {}).status,
            ptp::Status::invalid_parameter);
  IlcSearchParams bad;
  bad.max_factor = 0.9;  // below 1: no design could ever be allowed
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38, bad).status,
            ptp::Status::invalid_parameter);
  IlcSearchParams no_span;
  no_span.tau_max_s = std::nan("");
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38, no_span).status,
            ptp::Status::invalid_parameter);
  for (const auto& [lo, hi] : {std::pair<std::size_t, std::size_t>{0, 1}, {2, 1}, {1, 5}}) {
    IlcSearchParams order;  // band sections: at least one, a range, at most four
    order.min_sections = lo;
    order.max_sections = hi;
    EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38, order).status,
              ptp::Status::invalid_parameter);
  }
  auto unsorted = frf;
  std::swap(unsorted[3], unsorted[4]);
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(unsorted), 3.0, 1e-3, r, 38, {}).status,
            ptp::Status::invalid_parameter);
  std::vector<FrfPoint> one{frf.front()};
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(one), 3.0, 1e-3, r, 38, {}).status,
            ptp::Status::invalid_parameter);
  for (const std::size_t n : {std::size_t{1}, std::size_t{161}})  // the cycle: 2 .. the capacity
    EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 0, {}, n).status,
              ptp::Status::invalid_parameter);
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 100, {}, 100).status,
            ptp::Status::invalid_parameter);  // settled from beyond the cycle
}

// A cycle shorter than the array (an Ilc<T, N> with cycle_samples) is designed exactly as an
// array of that length; the samples beyond it are not read.
TEST(ChooseIlc, ARunTimeCycleIsTheShorterArray) {
  const auto frf = lag_stage(30.0, 1000.0);
  const auto r = ramp_move(4000);
  std::array<double, 100> head{};
  std::copy_n(r.begin(), head.size(), head.begin());
  auto tail_junk = r;
  for (std::size_t k = head.size(); k < tail_junk.size(); ++k) tail_junk[k] = 1e9;
  const auto a = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, head, 38, {});
  const auto b = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, tail_junk, 38, {}, head.size());
  ASSERT_EQ(a.status, ptp::Status::ok);
  ASSERT_EQ(b.status, ptp::Status::ok);
  EXPECT_EQ(a.tau_samples, b.tau_samples);
  EXPECT_EQ(a.sections, b.sections);
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_DOUBLE_EQ(a.k_ratio, b.k_ratio);
  EXPECT_DOUBLE_EQ(a.cutoff_hz, b.cutoff_hz);
  EXPECT_DOUBLE_EQ(a.score, b.score);
  EXPECT_DOUBLE_EQ(a.p_only_max, b.p_only_max);
  // and the full array scores differently (its rest is longer), so the length is really used
  const auto full = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38, {});
  EXPECT_NE(full.p_only_max, a.p_only_max);
}

// An integrator behind a fast lag (g = 1000 counts/(U s), 200 Hz), the 4000-count ramp move, Kp
// 3 and the design choose_ilc makes for them.
struct FastLag {
  std::vector<FrfPoint> frf = lag_stage(200.0, 1000.0);
  std::array<double, 160> r = ramp_move(4000);
  double kp = 3.0;
  IlcChoice c = choose_ilc(std::span<const FrfPoint>(frf), kp, 1e-3, r, 38, {});
};

// The predicted P-only error is the closed loop's: for an integrator behind a fast lag, the
// ramp's following error e = v / (Kp g) during the move's constant-speed middle.
TEST(ChooseIlc, PredictsThePOnlyError) {
  const FastLag f;
  const auto& [frf, r, kp, c] = f;
  ASSERT_EQ(c.status, ptp::Status::ok);
  const double vmax = 4000.0 * 1.875 / 0.015;  // counts/s at the middle of the fifth-order move
  EXPECT_NEAR(c.p_only_max, vmax / (kp * 1000.0), 0.1 * vmax / (kp * 1000.0));
  EXPECT_LT(c.move_max, 0.1 * c.p_only_max);  // ten cycles learn most of it
}

// ilc_model_learned: what the design learns on the FRF's model. For an integrator behind a fast
// lag, learning converges to the plant's inverse: in the move's constant-speed middle the
// feedforward is the speed over the integrator's gain, v = r' / g. No cycle learns nothing; a
// design that grows on the model is refused, not handed to the machine.
TEST(IlcModelLearned, ConvergesToThePlantsInverseAndRefusesGrowth) {
  const FastLag f;
  const auto& [frf, r, kp, c] = f;
  ASSERT_EQ(c.status, ptp::Status::ok);
  std::array<double, 160> v{};
  ASSERT_EQ(ilc_model_learned(std::span<const FrfPoint>(frf), kp, 1e-3, r, c, 200, v), ptp::Status::ok);
  const double vmax = 4000.0 * 1.875 / 0.015 / 1000.0;  // U at the middle of the fifth-order move
  EXPECT_NEAR(v[27], vmax, 0.05 * vmax);
  EXPECT_NEAR(v[100], 0.0, 0.02 * vmax);  // at rest after the move
  std::array<double, 160> none{};
  none.fill(1.0);
  ASSERT_EQ(ilc_model_learned(std::span<const FrfPoint>(frf), kp, 1e-3, r, c, 0, none), ptp::Status::ok);
  for (double x : none) EXPECT_NEAR(x, 0.0, 1e-9);
  IlcChoice grows = c;
  grows.k = 6.0 * kp;  // far beyond eq. 11's bound: |F| > 1 where the band passes
  EXPECT_EQ(ilc_model_learned(std::span<const FrfPoint>(frf), kp, 1e-3, r, grows, 40, v),
            ptp::Status::diverging);
  for (double x : v) EXPECT_EQ(x, 0.0);
  IlcChoice failed = c;
  failed.status = ptp::Status::diverging;
  EXPECT_EQ(ilc_model_learned(std::span<const FrfPoint>(frf), kp, 1e-3, r, failed, 40, v),
            ptp::Status::invalid_parameter);
}

// The band's order is searched with k, tau and the edge: the default range (one or two sections)
// keeps the better of the two single-order searches, and reports its order.
TEST(ChooseIlc, SearchesTheBandsOrder) {
  const auto frf = lag_stage(30.0, 1000.0);
  const auto r = ramp_move(4000);
  std::array<IlcChoice, 2> single{};
  for (std::size_t n = 1; n <= 2; ++n) {
    single[n - 1] = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38,
                               IlcSearchParams{.min_sections = n, .max_sections = n});
    ASSERT_EQ(single[n - 1].status, ptp::Status::ok);
    EXPECT_EQ(single[n - 1].sections, n);
  }
  const auto both = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38, {});
  ASSERT_EQ(both.status, ptp::Status::ok);
  const std::size_t better = single[1].score < single[0].score ? 2 : 1;
  EXPECT_EQ(both.sections, better);
  EXPECT_DOUBLE_EQ(both.score, single[better - 1].score);
  EXPECT_EQ(both.candidates, single[0].candidates + single[1].candidates);
}

// Every candidate obeys the growth bound, and with k and the band held, a slower stage (more
// lag) gets more look-ahead. (With all three free the optimum may trade tau for k and the band:
// on the default grid the slow stage takes a larger k and a lower band at the same tau.)
TEST(ChooseIlc, RespectsTheFactorBoundAndLeadsAMoreLaggingStage) {
  const auto r = ramp_move(4000);
  IlcSearchParams sp;
  sp.max_factor = 1.1;  // the lag stages have no design below the default bound
  sp.k_ratio_min = sp.k_ratio_max = 1.0;
  sp.k_steps = 1;
  sp.cutoff_min_hz = sp.cutoff_max_hz = 60.0;
  sp.cutoff_steps = 1;
  const auto fast_frf = lag_stage(60.0, 1000.0), slow_frf = lag_stage(20.0, 1000.0);
  const auto fast = choose_ilc(std::span<const FrfPoint>(fast_frf), 3.0, 1e-3, r, 38, sp);
  const auto slow = choose_ilc(std::span<const FrfPoint>(slow_frf), 3.0, 1e-3, r, 38, sp);
  ASSERT_TRUE(ptp::is_usable(fast.status)) << ptp::to_string(fast.status);
  ASSERT_TRUE(ptp::is_usable(slow.status)) << ptp::to_string(slow.status);
  std::printf("fast: tau %zu k/Kp %.2f band %.0f Hz; slow: tau %zu k/Kp %.2f band %.0f Hz\n",
              fast.tau_samples, fast.k_ratio, fast.cutoff_hz, slow.tau_samples, slow.k_ratio, slow.cutoff_hz);
  EXPECT_LE(fast.worst_factor, sp.max_factor);
  EXPECT_LE(slow.worst_factor, sp.max_factor);
  // the status is the design's own verdict on its targets: a warning exactly when it misses one
  for (const auto* c : {&fast, &slow})
    EXPECT_EQ(c->status, c->score > 1.0 ? ptp::Status::warn_targets_missed : ptp::Status::ok) << c->score;
  IlcSearchParams lax = sp;  // tolerances the slow stage's prediction meets: ok
  lax.move_tolerance = lax.settle_tolerance = 1e9;
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(slow_frf), 3.0, 1e-3, r, 38, lax).status, ptp::Status::ok);
  IlcSearchParams tight = sp;  // and tolerances no design meets: the warning, the design still given
  tight.move_tolerance = tight.settle_tolerance = 1e-9;
  const auto missed = choose_ilc(std::span<const FrfPoint>(slow_frf), 3.0, 1e-3, r, 38, tight);
  EXPECT_EQ(missed.status, ptp::Status::warn_targets_missed);
  EXPECT_GT(missed.k, 0.0);
  EXPECT_GT(slow.tau_samples, fast.tau_samples);
  // recompute the worst factor of the choice from the public formula: the same figure
  double wf = 0;
  for (const auto& p : slow_frf)
    wf = std::max(wf, ilc_factor_filtered(p, 3.0, slow.k, static_cast<double>(slow.tau_samples) * 1e-3,
                                          zero_phase_gain(p.freq_hz, slow.cutoff_hz, 1)));
  EXPECT_NEAR(wf, slow.worst_factor, 1e-12);
  // no design of the grid keeps |F| <= 1 on the slow stage: a status, not a design
  IlcSearchParams strict;
  strict.max_factor = 1.0;
  EXPECT_EQ(choose_ilc(std::span<const FrfPoint>(slow_frf), 3.0, 1e-3, r, 38, strict).status,
            ptp::Status::diverging);
}

// The look-ahead grid is a time: the same tau_max_s spans twice the samples at twice the rate.
// The slow stage wants more look-ahead than 1 ms, so the bound is what stops it.
TEST(ChooseIlc, TheLookAheadSpanIsATime) {
  const auto r = ramp_move(4000);
  const auto frf = lag_stage(20.0, 1000.0);
  IlcSearchParams sp;
  sp.max_factor = 1.1;
  sp.k_ratio_min = sp.k_ratio_max = 1.0;
  sp.k_steps = 1;
  sp.cutoff_min_hz = sp.cutoff_max_hz = 60.0;
  sp.cutoff_steps = 1;
  const auto free = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38, sp);
  ASSERT_TRUE(ptp::is_usable(free.status)) << ptp::to_string(free.status);
  ASSERT_GT(free.tau_samples, 1u);
  sp.tau_max_s = 0.001;
  const auto at1k = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 1e-3, r, 38, sp);
  const auto at2k = choose_ilc(std::span<const FrfPoint>(frf), 3.0, 0.5e-3, r, 38, sp);
  ASSERT_TRUE(ptp::is_usable(at1k.status)) << ptp::to_string(at1k.status);
  ASSERT_TRUE(ptp::is_usable(at2k.status)) << ptp::to_string(at2k.status);
  EXPECT_EQ(at1k.tau_samples, 1u);
  EXPECT_EQ(at2k.tau_samples, 2u);
}

TEST(DesignNoAllocation, FitAndSolve) {
  LeastSquares<8> ls;
  std::array<double, 8> w{};
  const auto n = ptp::test::count_allocations([&] {
    for (int k = 0; k < 100; ++k) {
      std::array<double, 8> r{};
      for (std::size_t i = 0; i < 8; ++i) r[i] = std::sin(0.3 * k + static_cast<double>(i * i));
      (void)ls.add(r, std::cos(0.1 * k));
    }
    (void)ls.solve(w, 1e-9);
    (void)remove_dc_gain(w);
  });
  EXPECT_EQ(n, 0u);
}

}  // namespace
