// SPDX-License-Identifier: MIT
// design::estimate_frf (design/frf_estimate.hpp): exact on a known discrete loop, unbiased in
// closed loop where H1 from the loop's own signals is not, paper 1's stage against the sampled
// model (sim/frf.hpp) over 1-500 Hz, paper 2's nut mode from the measured FRF at three stages, and
// the refusals (bad parameters, NaN, a record too short, a frequency with no excitation).
#include <ptp/design/frf_estimate.hpp>
#include <ptp/machine/excitation.hpp>
#include <ptp/sim/frf.hpp>
#include <ptp/sim/random.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <vector>

#include "../examples/common/frf_experiment.hpp"

namespace {

using ptp::design::Detrend;
using ptp::design::FrfEstimate;
using ptp::design::FrfEstimateParams;

constexpr double kPi = 3.141592653589793;

std::vector<FrfEstimate> points(const FrfEstimateParams& p, double lo, double hi, double per_decade) {
  std::vector<double> f(1000);
  f.resize(ptp::design::frf_frequencies(p, lo, hi, per_decade, f));
  std::vector<FrfEstimate> out(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) out[i].freq_hz = f[i];
  return out;
}

double db(double a, double b) { return 20.0 * std::log10(a / b); }
double deg(double a, double b) { return std::remainder(a - b, 2.0 * kPi) * 180.0 / kPi; }

// A first-order discrete plant y[k+1] = a y[k] + b u[k] under u = -Kp y + x, x a PRBS of period
// 1023 filling each segment (rectangular window): every point is exact to rounding.
TEST(FrfEstimate, ExactOnAKnownDiscreteLoop) {
  ptp::Excitation<double, ptp::excite::Prbs> ex;
  ASSERT_EQ(ex.set_params({.amplitude = 1.0, .prbs_order = 10, .repeats = 0}), ptp::Status::ok);
  const double a = 0.95, b = 0.1, kp = 2.0;
  std::vector<double> x, u, y;
  double yk = 0.0;
  for (int k = 0; k < 1023 * 9; ++k) {
    x.push_back(ex.step());
    u.push_back(-kp * yk + x.back());
    y.push_back(yk);
    yk = a * yk + b * u.back();
  }
  const FrfEstimateParams p{
      .segment_samples = 1023, .overlap_fraction = 0.0, .hann_window = false, .skip_samples = 1023};
  auto pts = points(p, 1.0, 499.0, 20.0);
  ASSERT_GT(pts.size(), 40u);
  const auto r = ptp::design::estimate_frf(x, u, y, p, pts);
  ASSERT_EQ(r.status, ptp::Status::ok);
  EXPECT_EQ(r.segments, 8u);
  EXPECT_EQ(r.trusted, pts.size());
  for (const auto& q : pts) {
    const std::complex<double> z1 = std::polar(1.0, -2.0 * kPi * q.freq_hz / 1000.0);
    const std::complex<double> g = b * z1 / (1.0 - a * z1);
    EXPECT_NEAR(db(q.magnitude, std::abs(g)), 0.0, 1e-9) << q.freq_hz;
    EXPECT_NEAR(deg(q.phase_rad, std::arg(g)), 0.0, 1e-7) << q.freq_hz;
    EXPECT_GT(q.coherence, 1.0 - 1e-9);
  }
}

// Closed loop with noise at the sensor: the noise reaches u through the controller, so H1 from u
// and y alone is pulled towards -1/C where the noise dominates; S_xy / S_xu is not.
TEST(FrfEstimate, TheExcitationRemovesTheClosedLoopBias) {
  ptp::Excitation<double, ptp::excite::Prbs> ex;
  ASSERT_EQ(ex.set_params({.amplitude = 1.0, .prbs_order = 15, .repeats = 0}), ptp::Status::ok);
  ptp::sim::Random noise(7);
  const double a = 0.99, b = 0.01, kp = 5.0;
  std::vector<double> x, u, y;
  double yk = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double measured = yk + 0.05 * noise.gaussian();
    x.push_back(ex.step());
    u.push_back(-kp * measured + x.back());
    y.push_back(measured);
    yk = a * yk + b * u.back();
  }
  const FrfEstimateParams p{.segment_samples = 1024};
  auto inst = points(p, 2.0, 400.0, 10.0), h1 = inst;
  ASSERT_EQ(ptp::design::estimate_frf(x, u, y, p, inst).status, ptp::Status::ok);
  ASSERT_EQ(ptp::design::estimate_frf(u, u, y, p, h1).status, ptp::Status::ok);
  double worst_inst = 0.0, worst_h1 = 0.0;
  for (std::size_t i = 0; i < inst.size(); ++i) {
    const std::complex<double> z1 = std::polar(1.0, -2.0 * kPi * inst[i].freq_hz / 1000.0);
    const double g = std::abs(b * z1 / (1.0 - a * z1));
    if (inst[i].trusted) worst_inst = std::fmax(worst_inst, std::fabs(db(inst[i].magnitude, g)));
    worst_h1 = std::fmax(worst_h1, std::fabs(db(h1[i].magnitude, g)));
  }
  EXPECT_GT(worst_h1, 6.0);  // H1 from the loop's signals
  EXPECT_LT(worst_inst, 0.5);
}

// Paper 1's stage, its linear part (the model's assumptions: no friction, cogging or ripple) with
// the random force, the 0.5 um encoder and a P loop: every trusted point from 1 to 500 Hz is within
// 1 dB and 5 degrees of the sampled model, and nearly all are trusted. (200 integration steps per
// period: at the default 20 the simulator's Euler steps lead its own model by up to 16 degrees at
// 447 Hz.)
TEST(FrfEstimate, PaperOneStageMatchesTheSampledModel) {
  ptp::sim::LinearStageParams stage;
  stage.substeps = 200;
  stage.friction = {};
  stage.friction.model = ptp::sim::FrictionModel::none;
  stage.disturbance.cogging_amplitude = stage.disturbance.ripple = 0.0;
  const ptp::ExcitationParams ex{.amplitude = 0.02, .prbs_order = 17, .repeats = 0};
  const auto rec = host::stage_experiment(stage, 150.0, ex, 60.0);
  const FrfEstimateParams p{.segment_samples = 4096, .detrend = Detrend::linear, .skip_samples = 1000};
  auto pts = points(p, 1.0, 500.0, 20.0);
  const auto r = ptp::design::estimate_frf(rec.excitation, rec.command, rec.position, p, pts);
  ASSERT_EQ(r.status, ptp::Status::ok);
  EXPECT_GE(r.trusted, pts.size() - 2);
  for (const auto& q : pts) {
    if (!q.trusted) continue;
    const auto m = ptp::sim::linear_stage_frf_sampled(stage, q.freq_hz);
    EXPECT_NEAR(db(q.magnitude, m.magnitude), 0.0, 1.0) << q.freq_hz << " Hz";
    EXPECT_NEAR(deg(q.phase_rad, m.phase_rad), 0.0, 5.0) << q.freq_hz << " Hz";
  }
}

// linear_stage_frf_simulated is what LinearStage does: a sine command's steady response (its
// Fourier coefficient over whole periods, friction and disturbance off) agrees within 0.01 dB and
// 0.05 degrees at 20 substeps, where the continuous model is more than 10 degrees off at 447 Hz;
// at 2000 substeps it is the sampled model's.
TEST(FrfEstimate, TheSimulatedStagesResponseIsTheSimulators) {
  ptp::sim::LinearStageParams stage;
  stage.friction = {};
  stage.friction.model = ptp::sim::FrictionModel::none;
  stage.disturbance = {};
  for (const double f : {5.0, 50.0, 200.0, 447.0}) {
    ptp::sim::LinearStage plant;
    ASSERT_EQ(plant.set_params(stage), ptp::Status::ok);
    std::complex<double> y{}, u{};
    double mean = 0.0;
    std::vector<double> xs;
    for (int k = 0; k < 4000; ++k) {  // 2 s to settle, then 2 s (whole periods of every f)
      const double c = 0.01 * std::sin(2.0 * kPi * f * k * stage.period);
      plant.step(c);
      if (k < 2000) continue;
      xs.push_back(plant.position());
      mean += plant.position() / 2000.0;
      u += c * std::polar(1.0, -2.0 * kPi * f * k * stage.period);
    }
    for (std::size_t i = 0; i < xs.size(); ++i)  // y[k + 1], the reading after the command c[k]
      y += (xs[i] - mean) * std::polar(1.0, -2.0 * kPi * f * static_cast<double>(2001 + i) * stage.period);
    const auto g = y / u;
    const auto m = ptp::sim::linear_stage_frf_simulated(stage, f);
    EXPECT_NEAR(db(std::abs(g), m.magnitude), 0.0, 0.01) << f << " Hz";
    EXPECT_NEAR(deg(std::arg(g), m.phase_rad), 0.0, 0.05) << f << " Hz";
    if (f > 400.0) {
      EXPECT_GT(std::fabs(deg(m.phase_rad, ptp::sim::linear_stage_frf_sampled(stage, f).phase_rad)), 10.0);
    }
  }
  stage.substeps = 2000;
  for (const double f : {5.0, 200.0, 447.0}) {
    const auto a = ptp::sim::linear_stage_frf_simulated(stage, f),
               b = ptp::sim::linear_stage_frf_sampled(stage, f);
    EXPECT_NEAR(db(a.magnitude, b.magnitude), 0.0, 0.05) << f << " Hz";
    EXPECT_NEAR(deg(a.phase_rad, b.phase_rad), 0.0, 0.5) << f << " Hz";
  }
}

// The same stage with its friction, cogging and ripple: dithering in place the friction's share
// of the low band is coherent (a periodic-looking nonlinearity, not noise) and biases points the
// coherence trusts; the slow motion (Excitation's motion(), 10 mm/s) keeps the axis sliding and
// brings every trusted point within 1 dB of the model.
TEST(FrfEstimate, TheSlowMotionKeepsFrictionOutOfTheEstimate) {
  ptp::sim::LinearStageParams stage;
  stage.substeps = 200;
  const FrfEstimateParams p{.segment_samples = 4096, .detrend = Detrend::linear, .skip_samples = 1000};
  double worst[2] = {0.0, 0.0};
  for (int moving = 0; moving < 2; ++moving) {
    const ptp::ExcitationParams ex{
        .amplitude = 0.005, .prbs_order = 17, .repeats = 0, .motion_counts_per_s = moving ? 20000.0 : 0.0};
    const auto rec = host::stage_experiment(stage, 150.0, ex, 120.0);
    auto pts = points(p, 1.0, 500.0, 20.0);
    ASSERT_EQ(ptp::design::estimate_frf(rec.excitation, rec.command, rec.position, p, pts).status,
              ptp::Status::ok);
    for (const auto& q : pts)
      if (q.trusted)
        worst[moving] = std::fmax(
            worst[moving],
            std::fabs(db(q.magnitude, ptp::sim::linear_stage_frf_sampled(stage, q.freq_hz).magnitude)));
  }
  EXPECT_GT(worst[0], 2.0);  // trusted, yet the friction's
  EXPECT_LT(worst[1], 1.0);
  std::printf("worst trusted magnitude error: %.2f dB in place, %.2f dB with the slow motion\n", worst[0],
              worst[1]);
}

// Paper 2's ball screw under a PD loop with a 2 mm/s slow motion: the measured FRF matches the
// model up to the nut mode, and the mode read from it is within 3 % of the true one on the X
// axis, at stiffness x0.1 (80 Hz) and at table mass x5 (117 Hz).
TEST(FrfEstimate, FindsTheNutModeWithinThreePercent) {
  struct Variant {
    double stiffness, mass;
  };
  for (const Variant v : {Variant{1.0, 1.0}, Variant{0.1, 1.0}, Variant{1.0, 5.0}}) {
    auto screw = ptp::sim::BallScrewParams::x_axis();
    screw.stiffness *= v.stiffness;
    screw.table_mass *= v.mass;
    const ptp::ExcitationParams ex{.amplitude = 0.2,
                                   .sample_rate_hz = 5000.0,
                                   .prbs_order = 17,
                                   .repeats = 0,
                                   .motion_counts_per_s = 0.002 / 1.24e-9};
    const auto rec = host::screw_experiment(screw, 13000.0 * v.mass, 300.0 * v.mass, ex, 20.0);
    const FrfEstimateParams p{
        .sample_rate_hz = 5000.0, .segment_samples = 8192, .detrend = Detrend::linear, .skip_samples = 5000};
    auto pts = points(p, 20.0, 2000.0, 100.0);
    ASSERT_EQ(ptp::design::estimate_frf(rec.excitation, rec.command, rec.position, p, pts).status,
              ptp::Status::ok);
    const double mode = screw.nut_mode_hz();
    std::size_t compared = 0;
    for (const auto& q : pts) {
      if (!q.trusted || q.freq_hz > mode) continue;
      const auto m = ptp::sim::ball_screw_frf_sampled(screw, q.freq_hz);
      EXPECT_NEAR(db(q.magnitude, m.magnitude), 0.0, 1.0) << q.freq_hz << " Hz, mode " << mode;
      EXPECT_NEAR(deg(q.phase_rad, m.phase_rad), 0.0, 5.0) << q.freq_hz << " Hz, mode " << mode;
      ++compared;
    }
    EXPECT_GT(compared, 20u) << mode;
    const auto res = ptp::design::frf_resonance(pts, 2, 20.0, 2000.0);
    ASSERT_EQ(res.status, ptp::Status::ok) << mode;
    EXPECT_NEAR(res.freq_hz / mode, 1.0, 0.03) << res.freq_hz << " Hz against " << mode;
    EXPECT_GT(res.peak_db, 6.0);
    std::printf("nut mode %.2f Hz: %.2f Hz from the measured FRF (%+.2f %%), %zu points compared\n", mode,
                res.freq_hz, 100.0 * (res.freq_hz / mode - 1.0), compared);
  }
}

// A rigid body has no resonance to find: a mass line (|G| w^2 flat) gives not_ready.
TEST(FrfEstimate, NoResonanceOnARigidBody) {
  std::vector<FrfEstimate> pts;
  for (double f = 10.0; f < 1000.0; f *= 1.1) {
    FrfEstimate q;
    q.freq_hz = f;
    q.magnitude = 1.0 / std::pow(2.0 * kPi * f, 2.0) * (1.0 + 0.01 * std::sin(f));
    q.trusted = true;
    pts.push_back(q);
  }
  EXPECT_EQ(ptp::design::frf_resonance(pts, 2, 10.0, 1000.0).status, ptp::Status::not_ready);
  EXPECT_EQ(ptp::design::frf_resonance(pts, 5, 10.0, 1000.0).status, ptp::Status::invalid_parameter);
}

// A mass-spring mode (100 Hz, damping 0.05) on a grid of 2 %: the point beside the peak left
// untrusted (as a sharp mode's leakage leaves it on the board) is passed over, within 1 % still;
// an untrusted point standing above the trusted peak stops it (the peak may be there).
TEST(FrfEstimate, AResonanceBesideAnUntrustedPoint) {
  std::vector<FrfEstimate> pts;
  for (double f = 20.0; f < 400.0; f *= 1.02) {
    const double r = f / 100.0;
    FrfEstimate q;
    q.freq_hz = f;
    q.magnitude = 1.0 / std::pow(2.0 * kPi * f, 2.0) / std::hypot(1.0 - r * r, 0.1 * r);
    q.trusted = true;
    pts.push_back(q);
  }
  std::size_t peak = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].magnitude * std::pow(pts[i].freq_hz, 2.0) >
        pts[peak].magnitude * std::pow(pts[peak].freq_hz, 2.0))
      peak = i;
  const auto all = ptp::design::frf_resonance(pts, 2, 20.0, 400.0);
  ASSERT_EQ(all.status, ptp::Status::ok);
  EXPECT_EQ(all.untrusted_near, 0u);
  pts[peak - 1].trusted = false;
  const auto beside = ptp::design::frf_resonance(pts, 2, 20.0, 400.0);
  ASSERT_EQ(beside.status, ptp::Status::ok);
  EXPECT_EQ(beside.untrusted_near, 1u);
  EXPECT_NEAR(beside.freq_hz / 100.0, 1.0, 0.01) << beside.freq_hz;
  pts[peak - 1].trusted = true;
  pts[peak].trusted = false;  // the highest point untrusted: the trusted maximum is a neighbour
  EXPECT_EQ(ptp::design::frf_resonance(pts, 2, 20.0, 400.0).status, ptp::Status::not_ready);
}

TEST(FrfEstimate, BadInputGetsAStatus) {
  std::vector<double> x(10000), u(10000), y(10000);
  ptp::sim::Random rnd(3);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = u[k] = y[k] = rnd.gaussian();
  FrfEstimateParams p{.segment_samples = 1024};
  auto pts = points(p, 10.0, 100.0, 5.0);
  ASSERT_EQ(ptp::design::estimate_frf(x, u, y, p, pts).status, ptp::Status::ok);
  EXPECT_NEAR(pts[0].magnitude, 1.0, 1e-12);  // y = u
  const auto before = pts[0];
  // the lengths, a frequency at Nyquist, the parameters
  EXPECT_EQ(ptp::design::estimate_frf(x, u, std::span(y).first(9000), p, pts).status,
            ptp::Status::invalid_parameter);
  auto at_nyquist = pts;
  at_nyquist.back().freq_hz = 500.0;
  EXPECT_EQ(ptp::design::estimate_frf(x, u, y, p, at_nyquist).status, ptp::Status::invalid_parameter);
  for (auto bad : {FrfEstimateParams{.segment_samples = 8}, FrfEstimateParams{.overlap_fraction = 0.95},
                   FrfEstimateParams{.coherence_min = 1.0}, FrfEstimateParams{.min_segments = 1},
                   FrfEstimateParams{.sample_rate_hz = NAN}})
    EXPECT_EQ(ptp::design::estimate_frf(x, u, y, bad, pts).status, ptp::Status::invalid_parameter);
  // a NaN in a signal: nothing estimated
  y[5000] = NAN;
  EXPECT_EQ(ptp::design::estimate_frf(x, u, y, p, pts).status, ptp::Status::not_finite);
  EXPECT_EQ(pts[0].magnitude, before.magnitude);
  y[5000] = 0.0;
  // too few segments for a coherence that means something
  EXPECT_EQ(ptp::design::estimate_frf(std::span(x).first(2000), std::span(u).first(2000),
                                      std::span(y).first(2000), p, pts)
                .status,
            ptp::Status::not_ready);
  // a multisine excites only its lines: between them the point is refused, the others estimated
  ptp::Excitation<double, ptp::excite::Multisine<1024>> ms;
  ASSERT_EQ(ms.set_params({.amplitude = 1.0, .f_min_hz = 20.0, .f_max_hz = 40.0, .repeats = 0}),
            ptp::Status::ok);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = u[k] = y[k] = ms.step();
  const FrfEstimateParams rect{.segment_samples = 1024, .overlap_fraction = 0.0, .hann_window = false};
  std::vector<FrfEstimate> two(2);
  two[0].freq_hz = 1000.0 / 1024.0 * 25.0;   // a line
  two[1].freq_hz = 1000.0 / 1024.0 * 100.0;  // no line
  EXPECT_EQ(ptp::design::estimate_frf(x, u, y, rect, two).status, ptp::Status::ill_conditioned);
  EXPECT_TRUE(two[0].trusted);
  EXPECT_NEAR(two[0].magnitude, 1.0, 1e-12);
  EXPECT_FALSE(two[1].trusted);
  EXPECT_EQ(two[1].coherence, 0.0);
}

// The frequencies sit on the segment's bins, ascending, none twice, below Nyquist.
TEST(FrfEstimate, FrequenciesOnTheBins) {
  const FrfEstimateParams p{.sample_rate_hz = 1000.0, .segment_samples = 1000};
  std::vector<double> f(500);
  f.resize(ptp::design::frf_frequencies(p, 0.5, 2000.0, 30.0, f));
  ASSERT_GT(f.size(), 50u);
  EXPECT_EQ(f.front(), 1.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i], std::round(f[i])) << "a bin of 1 Hz";
    if (i > 0) {
      EXPECT_GT(f[i], f[i - 1]);
    }
    EXPECT_LT(f[i], 500.0);
  }
  std::vector<double> none(4);
  EXPECT_EQ(ptp::design::frf_frequencies(p, 10.0, 5.0, 30.0, none), 0u);
}

}  // namespace
