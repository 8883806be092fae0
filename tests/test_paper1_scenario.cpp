// SPDX-License-Identifier: MIT
// Paper 1 reproduced on the simulated stage: the targets as regression tests, and the
// float, double and fixed-point loops agreeing within one encoder count.
#include <gtest/gtest.h>

#include "../examples/paper1/procedure.hpp"
#include "../examples/paper1/scenario.hpp"

namespace {

using namespace paper1;

const IlcResult<double>& ours() {
  static const IlcResult<double> r = [] {
    paper1::Setup s;
    s.ilc_cycles = 40;
    return run_ilc<double>(s);
  }();
  return r;
}

TEST(Paper1Ilc, PonlyResemblesThePaper) {
  const auto& c1 = ours().cycles.front();
  EXPECT_NEAR(ours().lag_ms, 4.5, 0.5);       // paper: 4.5 ms
  EXPECT_NEAR(c1.max_err_um, 1000.0, 150.0);  // paper: about 1 mm
  EXPECT_NEAR(c1.overshoot_um, 65.0, 15.0);   // paper: 65 um
  EXPECT_GT(c1.settle_ms, 30.0);              // paper: 65 ms (tens of ms)
}

TEST(Paper1Ilc, TargetsMetByCycle10) {
  const auto& c10 = ours().cycles[9];
  EXPECT_LE(c10.overshoot_um, 8.0);
  EXPECT_LE(c10.settle_ms, 3.0);
  EXPECT_LE(c10.max_err_um, 20.0);
}

// The linear per-cycle factor of our band exceeds 1 near the 73 Hz mode (ptp_paper1 prints it);
// on the simulated stage the learning nevertheless stays converged over many cycles.
TEST(Paper1Ilc, OurBandStaysConvergedOver300Cycles) {
  paper1::Setup s;
  s.ilc_cycles = 300;
  ASSERT_EQ(s.ilc.divergence_cycles, 3u);  // the default guard is on, and never trips here
  const auto r = run_ilc<double>(s);
  EXPECT_EQ(r.frozen_at, 0);
  for (std::size_t c = 9; c < r.cycles.size(); ++c) {
    ASSERT_LE(r.cycles[c].max_err_um, 8.0) << "cycle " << c + 1;
    ASSERT_LE(r.cycles[c].settle_ms, 3.0) << "cycle " << c + 1;
  }
}

TEST(Paper1Ilc, PaperGainsAreSlowerOnThisPlant) {
  paper1::Setup s;
  s.ilc_k_ratio = 0.25;
  s.ilc.tau_samples = 4;
  s.ilc.cutoff_hz = 50.0;
  s.ilc_cycles = 10;
  const auto r = run_ilc<double>(s);
  EXPECT_GT(r.cycles.back().max_err_um, 5 * ours().cycles[9].max_err_um);  // docs/design_notes.md: it stalls
}

std::vector<double> our_fir() {
  paper1::Setup s;
  auto f = fit_increment_fir<10, 8, true>(ours().xr_counts, ours().vhat_units, s.fir_ridge, s.tail_pole());
  EXPECT_EQ(f.status, ptp::Status::ok);
  return f.coeffs;
}

Metrics worst_case(const paper1::Setup& s, const std::vector<double>& c, const Moves& mv, double t_end) {
  Metrics w;
  for (int seed = 1; seed <= 3; ++seed) {
    const auto tr = run_our_fir<double>(s, c, mv, t_end, static_cast<std::uint64_t>(seed));
    for (std::size_t i = 0; i < mv.size(); ++i) {
      const auto m = segment_metrics(tr, mv, i, t_end);
      w.overshoot_um = std::max(w.overshoot_um, m.overshoot_um);
      w.settle_ms = std::max(w.settle_ms, m.settle_ms);
      w.max_err_um = std::max(w.max_err_um, m.max_err_um);
    }
  }
  return w;
}

// The ILC designed from an FRF measured on the simulated stage (an excitation with the P loop
// closed and a slow motion, design::estimate_frf) meets the paper's targets by the same cycle
// (+-1) as the design from the stage's model, cold and warm-started.
TEST(Paper1IlcDesign, FromAMeasuredFrfAsFromTheModel) {
  paper1::Setup s;
  s.seeds = 1;
  const auto measured = measured_stage_frf(s, 60.0);
  ASSERT_GT(measured.size(), 20u);
  std::printf("measured: %zu trusted points, %g-%g Hz\n", measured.size(), measured.front().freq_hz,
              measured.back().freq_hz);
  const auto from_model = design_ilc(s, stage_frf(s.plant));
  const auto from_measured = design_ilc(s, measured);
  ASSERT_EQ(from_model.status, ptp::Status::ok);
  ASSERT_EQ(from_measured.status, ptp::Status::ok);
  int first[2][2] = {};  // [model, measured][cold, warm]
  for (int m = 0; m < 2; ++m)
    for (int warm = 0; warm < 2; ++warm) {
      paper1::Setup r = s;
      r.measured_frf_s = m == 1 ? 60.0 : 0.0;
      apply(r, m == 1 ? from_measured : from_model);
      r.ilc_warm_cycles = warm == 1 ? 40u : 0u;
      r.ilc_cycles = 15;
      first[m][warm] = first_meeting(run_ilc<double>(r).cycles);
    }
  for (int warm = 0; warm < 2; ++warm) {
    ASSERT_GT(first[0][warm], 0) << warm;
    ASSERT_GT(first[1][warm], 0) << warm;
    EXPECT_LE(std::abs(first[1][warm] - first[0][warm]), 1)
        << (warm ? "warm" : "cold") << ": model " << first[0][warm] << ", measured " << first[1][warm];
  }
  std::printf(
      "model: k/Kp %g tau %zu band %g Hz, cycle %d cold / %d warm; measured: k/Kp %g tau %zu band %g Hz, "
      "cycle %d cold / %d warm\n",
      from_model.k_ratio, from_model.tau_samples, from_model.cutoff_hz, first[0][0], first[0][1],
      from_measured.k_ratio, from_measured.tau_samples, from_measured.cutoff_hz, first[1][0], first[1][1]);
}

// The harder stages of issue 37, from FRFs measured on them: with mass x2 and with plant.kv halved
// eq. 4's best design is predicted to miss the targets and does (not met by cycle 10 from a cold
// start); the learning filter choose_ilc fits to the measured FRF meets them by cycle 10, cold
// and warm-started. With plant.lowpass_hz halved the P loop itself is unstable at Kp 200 (gain
// margin 0.76 on the model's FRF; the measurement sees no coherent point): no design is given.
// The harder stages' table of --sweep (harder_one, the model's FRF), as docs/paper1.md states it:
// the nominal stage keeps cycle 7 cold / 2 warm with eq. 4; the learning filter brings mass x2 and
// kv x0.5 to the targets by cycle 10 both ways; lowpass x0.5's unstable P loop is run at the Kp
// of a 6 dB margin (76 1/s), where the designed ILC meets them by cycle 10 cold and warm with the
// procedure's learning window (learn_after 40 ms), and a cold start does not in 12 without it
// (the ILC then learns the rest's stick-slip, and the axis slips out of the band at the cycle's end).
TEST(Paper1IlcDesign, TheHarderStagesTable) {
  paper1::Setup s;
  s.seeds = 1;
  const auto nominal = harder_one(s, {"nominal"});
  EXPECT_EQ(nominal.kp, s.kp);
  EXPECT_EQ(nominal.eq4_cold, 7);
  EXPECT_EQ(nominal.eq4_warm, 2);
  EXPECT_TRUE(nominal.met());
  for (const HarderVariant v : {HarderVariant{"mass x2", 2.0}, HarderVariant{"kv x0.5", 1, 0.5}}) {
    const auto r = harder_one(s, v);
    EXPECT_EQ(r.eq4.status, ptp::Status::warn_targets_missed) << v.name;
    EXPECT_GT(r.filter.taps, 1u) << v.name;
    EXPECT_TRUE(r.met()) << v.name << ": filter cold " << r.filter_cold << ", warm " << r.filter_warm;
  }
  const auto lp = harder_one(s, {"lowpass x0.5", 1, 1, 0.5});
  EXPECT_NEAR(lp.kp, 200.0 * 0.76 / 2.0, 1.0);  // the Kp of a 6 dB margin
  EXPECT_NEAR(lp.gain_margin, 2.0, 0.05);
  EXPECT_GT(lp.filter_warm, 0);
  EXPECT_LE(lp.filter_warm, 10);
  EXPECT_GT(lp.filter.window_samples, 0u);
  EXPECT_TRUE(lp.met()) << "filter cold " << lp.filter_cold << ", warm " << lp.filter_warm;
  paper1::Setup whole = s;
  whole.ilc_learn_after_s = 0.0;  // the whole cycle learns (the paper's)
  const auto lp_whole = harder_one(whole, {"lowpass x0.5", 1, 1, 0.5});
  EXPECT_EQ(lp_whole.filter.window_samples, 0u);
  EXPECT_FALSE(lp_whole.met()) << "cold " << lp_whole.filter_cold;
}

TEST(Paper1IlcDesign, ALearningFilterLearnsTheHarderStages) {
  struct Variant {
    const char* name;
    double mass, kv;
  };
  for (const Variant v : {Variant{"mass x2", 2.0, 1.0}, Variant{"kv x0.5", 1.0, 0.5}}) {
    paper1::Setup s;
    s.seeds = 1;
    s.plant.mass *= v.mass;
    s.plant.kv *= v.kv;
    s.measured_frf_s = 60.0;
    const auto frf = design_frf(s);
    ASSERT_GT(frf.size(), 20u) << v.name;
    const auto eq4 = design_ilc(s, frf);
    EXPECT_EQ(eq4.status, ptp::Status::warn_targets_missed) << v.name;
    s.ilc_learning_taps = paper1::kLearningTaps;
    const auto lf = design_ilc(s, frf);
    ASSERT_EQ(lf.status, ptp::Status::ok) << v.name;
    EXPECT_GT(lf.taps, 1u) << v.name;
    EXPECT_LE(lf.worst_factor, 1.0025) << v.name;
    int first[2][2] = {};  // [eq. 4, filter][cold, warm]
    for (int f = 0; f < 2; ++f)
      for (int warm = 0; warm < 2; ++warm) {
        paper1::Setup r = s;
        apply(r, f == 1 ? lf : eq4);
        r.ilc_warm_cycles = warm == 1 ? 40u : 0u;
        r.ilc_cycles = 12;
        first[f][warm] = first_meeting(run_ilc<double>(r).cycles);
      }
    EXPECT_TRUE(first[0][0] < 0 || first[0][0] > 10) << v.name << ": eq. 4 cold met at " << first[0][0];
    for (int warm = 0; warm < 2; ++warm) {
      EXPECT_GT(first[1][warm], 0) << v.name << (warm ? " warm" : " cold");
      EXPECT_LE(first[1][warm], 10) << v.name << (warm ? " warm" : " cold");
    }
    std::printf(
        "%s: eq. 4 (k/Kp %g, tau %zu, %g Hz) cycle %d cold / %d warm; filter of %zu taps (alpha %g, tau %zu, "
        "%g Hz, |F| %.4f) cycle %d cold / %d warm\n",
        v.name, eq4.k_ratio, eq4.tau_samples, eq4.cutoff_hz, first[0][0], first[0][1], lf.taps, lf.alpha,
        lf.tau_samples, lf.cutoff_hz, lf.worst_factor, first[1][0], first[1][1]);
  }
  paper1::Setup lp;
  lp.plant.lowpass_hz *= 0.5;
  lp.ilc_learning_taps = paper1::kLearningTaps;
  const auto d = design_ilc(lp, stage_frf(lp.plant));
  EXPECT_EQ(d.status, ptp::Status::inconsistent);
  EXPECT_LT(d.gain_margin, 1.0);
  EXPECT_TRUE(measured_stage_frf(lp, 60.0).empty());  // a limit cycle, not a response to the excitation
  paper1::Setup nominal;
  EXPECT_GT(design_ilc(nominal, stage_frf(nominal.plant)).gain_margin, 1.5);
}

// The ILC designed from the stage's FRF (choose_ilc): it predicts the P-only error the
// simulation measures and leads the heavier (more lagging) table of issue 16 (mass x1.5) more.
// Its growth bound is what keeps learning converged over hundreds of cycles: with |F| allowed
// up to 1.1 the heavier table learns the targets sooner than the nominal design does, but its
// error then grows (the linear prediction coming true); within the default bound it does not.
TEST(Paper1IlcDesign, FromTheFrfOnAHeavierTable) {
  paper1::Setup s;
  s.seeds = 1;
  const auto nominal = design_ilc(s, stage_frf(s.plant));
  ASSERT_EQ(nominal.status, ptp::Status::ok);
  const auto p_only = run_ilc<double>(s).cycles.front().max_err_um;
  EXPECT_NEAR(nominal.p_only_max * kCount * 1e6, p_only, 0.02 * p_only);

  paper1::Setup heavy = s;
  heavy.plant.mass *= 1.5;
  heavy.ilc_cycles = 300;
  const int fixed = first_meeting(run_ilc<double>(heavy).cycles);
  const auto frf = stage_frf(heavy.plant);
  // the worst of cycles 251-300 against the worst of cycles 10-50: a window, because a single
  // cycle wanders with its noise seed (4-15 um over 800 cycles with either band order here)
  const auto window = [](const std::vector<Metrics>& cs, std::size_t from, std::size_t to) {
    double w = 0.0;
    for (std::size_t c = from - 1; c < to; ++c) w = std::max(w, cs[c].max_err_um);
    return w;
  };
  const auto growth = [&](const std::vector<Metrics>& cs) {
    return window(cs, 251, 300) / window(cs, 10, 50);
  };
  ptp::design::IlcSearchParams loose;
  loose.max_factor = 1.1;
  const auto fast = design_ilc(heavy, frf, loose);
  ASSERT_TRUE(ptp::is_usable(fast.status)) << ptp::to_string(fast.status);
  EXPECT_GT(fast.tau_samples, nominal.tau_samples);
  EXPECT_GT(fast.worst_factor, 1.0025);
  paper1::Setup h1 = heavy;
  apply(h1, fast);
  h1.ilc.divergence_cycles = 0;  // unguarded: the design itself grows
  const auto r1 = run_ilc<double>(h1);
  ASSERT_GT(first_meeting(r1.cycles), 0);
  EXPECT_LT(first_meeting(r1.cycles), fixed < 0 ? 301 : fixed);
  EXPECT_GT(growth(r1.cycles), 5.0);
  EXPECT_EQ(r1.frozen_at, 0);
  // with the default guard the growth is caught: learning freezes, and the error stays below
  // what the unguarded learning reaches
  h1.ilc.divergence_cycles = paper1::Setup{}.ilc.divergence_cycles;
  const auto g1 = run_ilc<double>(h1);
  EXPECT_GT(g1.frozen_at, first_meeting(r1.cycles));
  EXPECT_LT(window(g1.cycles, 251, 300), 0.5 * window(r1.cycles, 251, 300));

  const auto safe = design_ilc(heavy, frf);
  // its own verdict: the linear model predicts the targets missed at cycle 10 (the simulation
  // meets them at cycle 14), so the design comes with the warning, and is still the best found
  ASSERT_EQ(safe.status, ptp::Status::warn_targets_missed);
  EXPECT_GT(safe.score, 1.0);
  EXPECT_LE(safe.worst_factor, 1.0025);
  paper1::Setup h2 = heavy;
  apply(h2, safe);
  const auto r2 = run_ilc<double>(h2);
  EXPECT_EQ(r2.frozen_at, 0);  // the guard does not trip on a design that does not grow
  EXPECT_LT(growth(r2.cycles), 2.0);
  EXPECT_LT(window(r2.cycles, 10, 300), 20.0);  // never back beyond the move target
  // the default grid finds a design that learns this table: 14 cycles, with a two-section band
  // (a grid half as fine chose k/Kp 0.5, tau 7, 90 Hz, which had not met the targets after 40
  // cycles); the best one-section design needs 18
  EXPECT_GT(first_meeting(r2.cycles), 0);
  EXPECT_LE(first_meeting(r2.cycles), 20);
  EXPECT_EQ(safe.sections, 2u);
  const auto one = design_ilc(heavy, frf, {.min_sections = 1, .max_sections = 1});
  ASSERT_TRUE(ptp::is_usable(one.status)) << ptp::to_string(one.status);
  EXPECT_EQ(one.sections, 1u);
  EXPECT_GT(one.score, safe.score);
  paper1::Setup h3 = heavy;
  h3.ilc_cycles = 40;
  apply(h3, one);
  const int met_one = first_meeting(run_ilc<double>(h3).cycles);
  EXPECT_TRUE(met_one < 0 || met_one > first_meeting(r2.cycles));
}

// The check in motion of the sweep: on friction x2 (the ILC designed from that stage's FRF, our
// FIR fitted to what it learned) the nominal SMC fails cases that a larger amplitude passes; the
// check keeps the better SMC and never raises the in-layer gain beyond twice the nominal.
// The warm start (design::ilc_model_learned on the stage's FRF) is what the same ILC learns in the
// time domain on the linear stage (no friction, cogging, ripple or noise, a fine encoder): within
// 2 % of the signal's peak after 40 cycles, on the nominal and the heavier table. On the full
// stage it meets the ILC targets by cycle 10 where the cold start needs 14 (mass x1.5).
TEST(Paper1Ilc, TheWarmStartIsWhatTheModelLearns) {
  for (const double mass : {1.0, 1.5}) {
    paper1::Setup s;
    s.plant.mass *= mass;
    apply(s, design_ilc(s, stage_frf(s.plant)));
    paper1::Setup lin = s;
    lin.plant.friction.coulomb = lin.plant.friction.breakaway = 0.0;
    lin.plant.disturbance.cogging_amplitude = lin.plant.disturbance.ripple =
        lin.plant.disturbance.random_std = 0.0;
    lin.plant.encoder.resolution = 1e-9;
    const auto learned = run_ilc<double>(lin);
    std::array<double, kIlcCapacity> v0{};
    s.ilc_warm_cycles = 40;
    ASSERT_EQ(ilc_warm_start(s, v0), ptp::Status::ok);
    // the learned signal is the learning window's samples; the warm start is 0 beyond them
    ASSERT_EQ(learned.vhat_units.size(), s.ilc_window());
    double diff = 0.0, peak = 0.0;
    for (std::size_t k = 0; k < s.cycle(); ++k) {
      const double v = k < learned.vhat_units.size() ? learned.vhat_units[k] : 0.0;
      diff = std::max(diff, std::fabs(v0[k] - v));
      peak = std::max(peak, std::fabs(v));
    }
    std::printf("mass x%.1f: the model's v^ against the simulated linear stage's: %.1f U of %.0f U\n", mass,
                diff, peak);
    EXPECT_LT(diff, 0.02 * peak);
    if (mass > 1.0) {
      const int warm = first_meeting(run_ilc<double>(s).cycles);
      s.ilc_warm_cycles = 0;
      const int cold = first_meeting(run_ilc<double>(s).cycles);
      std::printf("mass x1.5: targets met at cycle %d warm, %d cold\n", warm, cold);
      EXPECT_GT(warm, 0);
      EXPECT_LE(warm, 10);
      EXPECT_GT(cold, 10);
    }
  }
}

/// The stage with twice the friction, its ILC designed from its FRF into `s`, and what it learned.
IlcResult<double> learned_on_rough_stage(paper1::Setup& s) {
  s.plant.friction.coulomb *= 2.0;
  s.plant.friction.breakaway *= 2.0;
  const auto c = design_ilc(s, stage_frf(s.plant));
  EXPECT_EQ(c.status, ptp::Status::ok);
  apply(s, c);
  return run_ilc<double>(s);
}
TEST(Paper1Check, AdaptsTheSmcWhenACaseFails) {
  paper1::Setup s;
  s.seeds = 2;
  const auto ilc = learned_on_rough_stage(s);
  const auto fit = fit_increment_fir<10, 8, true>(ilc.xr_counts, ilc.vhat_units, s.fir_ridge, s.tail_pole());
  ASSERT_EQ(fit.status, ptp::Status::ok);
  const MotionCheck mc = check_in_motion(s, fit.coeffs);
  EXPECT_GE(mc.nominal_fails, 2);
  EXPECT_LT(mc.fails, mc.nominal_fails);
  int n = 0;
  for (const auto& m : mc.cases) n += check_fails(m) ? 1 : 0;
  EXPECT_EQ(n, mc.fails);
  const double gain = mc.smc.f_max * mc.smc.lambda_per_sample / mc.smc.delta;
  EXPECT_LE(gain, 2.0 * s.smc.f_max * s.smc.lambda_per_sample / s.smc.delta + 1e-12);
  EXPECT_GT(mc.smc.f_max, s.smc.f_max);
}

// The wider layers of the check: with the amplitude and the layer both four times the nominal
// (the same in-layer gain), the saturated term pushes harder against the force ripple of the
// stair (case 3b) than the nominal SMC or the doubled one, on the nominal stage.
// The nominal stage with 2 seeds, the ILC designed from its FRF and learned (with the procedure's
// learning window unless learn_after_s says otherwise), and our FIR fitted.
struct Designed {
  paper1::Setup s;
  IlcResult<double> ilc;
  FirFit fit;
};
Designed designed_nominal(double learn_after_s = paper1::Setup{}.ilc_learn_after_s) {
  Designed r;
  r.s.seeds = 2;
  r.s.ilc_learn_after_s = learn_after_s;
  const auto c = design_ilc(r.s, stage_frf(r.s.plant));
  EXPECT_EQ(c.status, ptp::Status::ok);
  apply(r.s, c);
  r.ilc = run_ilc<double>(r.s);
  r.fit = fit_ours_fir(r.s, r.ilc);
  EXPECT_EQ(r.fit.status, ptp::Status::ok);
  return r;
}

TEST(Paper1Check, AWiderLayerPushesAgainstTheRipple) {
  // the ILC learning the whole cycle: its FIR leaves the stair's ripple to the SMC (with the
  // window the FIR leaves about as much, 17.5 um, which either layer leaves alike)
  const Designed d = designed_nominal(0.0);  // named members: Clang 14 cannot capture structured bindings
  const paper1::Setup& s = d.s;
  const FirFit& fit = d.fit;
  ASSERT_EQ(fit.status, ptp::Status::ok);
  const auto stair = [&](double amp, double layer) {
    paper1::Setup sc = s;
    sc.smc.f_max *= amp;
    sc.smc.delta *= layer;
    return check_cases(sc, fit.coeffs)[4].overshoot_um;
  };
  const double nominal = stair(1, 1), doubled = stair(2, 2), wide = stair(4, 4);
  std::printf("case 3b overshoot: nominal %.1f, x2 %.1f, x4 %.1f um\n", nominal, doubled, wide);
  EXPECT_LT(wide, nominal - 1.0);
  EXPECT_LT(wide, doubled);
  EXPECT_TRUE(std::any_of(kSmcCandidates.begin(), kSmcCandidates.end(),
                          [](const auto& f) { return f[0] == 4.0 && f[1] == 4.0; }));
}

// The ripple table fitted from the base move learned at four places takes the stair (case 3b),
// whose last moves run where the thrust differs from the base move's place, within the check's
// 12 um; without it the overshoot is the force ripple's. A table fitted to a stage without
// ripple is flat: the fit finds what the plant has, not a shape of its own.
TEST(Paper1Check, TheRippleTableTakesTheStair) {
  const Designed d = designed_nominal();
  const paper1::Setup& s = d.s;
  const IlcResult<double>& ilc = d.ilc;
  const FirFit& fit = d.fit;
  ASSERT_EQ(fit.status, ptp::Status::ok);
  const RippleResult r = fit_ripple(s, ilc, fit);
  ASSERT_EQ(r.status, ptp::Status::ok);
  const double with = check_cases(with_ripple(s, r), fit.coeffs)[4].overshoot_um;
  const double without = check_cases(s, fit.coeffs)[4].overshoot_um;
  std::printf("case 3b overshoot: %.1f um without the ripple table, %.1f with it (g_a +- %.3f)\n", without,
              with, r.accel_amplitude);
  EXPECT_GT(without, kCheckOvershootUm);
  EXPECT_LE(with, kCheckOvershootUm);
  EXPECT_LT(with, 0.5 * without);

  paper1::Setup flat = s;
  flat.plant.disturbance.ripple = 0.0;
  const auto ilc_flat = run_ilc<double>(flat);
  const auto fit_flat = fit_ours_fir(flat, ilc_flat);
  const RippleResult rf = fit_ripple(flat, ilc_flat, fit_flat);
  ASSERT_EQ(rf.status, ptp::Status::ok);
  EXPECT_LT(rf.accel_amplitude, 0.2 * r.accel_amplitude);

  paper1::Setup none = s;
  none.ripple_pitch_m = 0.0;
  EXPECT_EQ(fit_ripple(none, ilc, fit).status, ptp::Status::not_ready);
  EXPECT_FALSE(with_ripple(none, fit_ripple(none, ilc, fit)).has_ripple_table());
  EXPECT_FALSE(with_ripple(with_ripple(s, r), {}).has_ripple_table());  // a failed refit clears the table
}

// With twice the friction, the FIR fitted to the base move alone learns the friction as part of
// its velocity and inertia terms: case 1 (2.4 times the speed) gets too much of it after the move,
// slips past the target and sticks there (stick-slip, far beyond 5 ms). The friction term fitted
// with the FIR on the base move and a second move of another speed takes case 1 within 5 ms, and
// its gain grows with the plant's friction.
TEST(Paper1Check, TheFrictionTermTakesCaseOneOnARoughStage) {
  const Designed nominal = designed_nominal();
  paper1::Setup s = nominal.s;
  const auto ilc = learned_on_rough_stage(s);
  ASSERT_TRUE(s.has_friction_term());
  const auto with = fit_ours_fir(s, ilc);
  ASSERT_EQ(with.status, ptp::Status::ok);
  paper1::Setup plain = s;
  plain.friction_move_m = 0.0;
  ASSERT_FALSE(plain.has_friction_term());
  const auto without = fit_ours_fir(plain, ilc);
  ASSERT_EQ(without.status, ptp::Status::ok);
  EXPECT_EQ(without.coeffs.back(), 0.0);
  const double gain = with.coeffs.back(), gain_nominal = nominal.fit.coeffs.back();
  const auto c_with = check_cases(s, with.coeffs), c_without = check_cases(plain, without.coeffs);
  std::printf(
      "friction x2, case 1: %.1f um / %.0f ms without the friction term, %.1f um / %.0f ms with it "
      "(gain %.1f U; nominal stage %.1f U; F_c / kv %.1f U)\n",
      c_without[1].overshoot_um, c_without[1].settle_ms, c_with[1].overshoot_um, c_with[1].settle_ms, gain,
      gain_nominal, s.plant.friction.coulomb / s.plant.kv / paper1::kU);
  EXPECT_GT(c_without[1].settle_ms, 4.0 * kCheckSettleMs);  // stick-slip, not a near miss
  EXPECT_LE(c_with[1].settle_ms, kCheckSettleMs);
  EXPECT_LE(c_with[1].overshoot_um, kCheckOvershootUm);
  EXPECT_GT(gain_nominal, 0.0);
  EXPECT_GT(gain, 1.5 * gain_nominal);
}

// The sweep's second design step: on the lighter table (mass x0.7) the procedure with Kp 200
// settles cases by stick-slip (tens of ms past the 5 ms limit); redone with Kp lowered by a
// quarter it passes every case. The check in motion keeps the Kp that fails less.
TEST(Paper1Check, ALowerKpSettlesTheLighterTable) {
  const auto procedure = [](double kp) {
    paper1::Setup s;
    s.seeds = 2;
    s.plant.mass *= 0.7;
    s.kp = kp;
    // the one-section band (the sweep tries both orders; the FIR fitted to what the two-section
    // design learns settles case 1 in 7 ms on this table at Kp 150)
    const auto c = design_ilc(s, stage_frf(s.plant), {.min_sections = 1, .max_sections = 1});
    EXPECT_EQ(c.status, ptp::Status::ok);
    EXPECT_EQ(c.sections, 1u);
    apply(s, c);
    const auto ilc = run_ilc<double>(s);
    const auto fit =
        fit_increment_fir<10, 8, true>(ilc.xr_counts, ilc.vhat_units, s.fir_ridge, s.tail_pole());
    EXPECT_EQ(fit.status, ptp::Status::ok);
    return std::pair{first_meeting(ilc.cycles), check_in_motion(s, fit.coeffs)};
  };
  const auto [met200, at200] = procedure(200.0);
  const auto [met150, at150] = procedure(150.0);
  EXPECT_GE(at200.fails, 1);
  double worst_settle = 0.0;
  for (const auto& m : at200.cases) worst_settle = std::max(worst_settle, m.settle_ms);
  EXPECT_GT(worst_settle, 4.0 * kCheckSettleMs);  // stick-slip, not a near miss
  EXPECT_EQ(at150.fails, 0);
  EXPECT_GT(met150, 0);
  EXPECT_LE(met150, 10);
  (void)met200;
}

// Case 3b (a stair to 12 mm) overshoots because of the force ripple: the FIR learned the base move
// at 0-2 mm. Without the ripple every move of the stair is within a few um.
TEST(Paper1Check, TheStairsOvershootIsTheForceRipple) {
  paper1::Setup s;
  s.seeds = 2;
  const auto c = our_fir();
  const auto with = check_cases(s, c);
  EXPECT_GT(with[4].overshoot_um, kCheckOvershootUm);
  paper1::Setup flat = s;
  flat.plant.disturbance.ripple = 0.0;
  flat.ilc_cycles = 40;
  const auto ilc = run_ilc<double>(flat);
  const auto fit =
      fit_increment_fir<10, 8, true>(ilc.xr_counts, ilc.vhat_units, flat.fir_ridge, flat.tail_pole());
  ASSERT_EQ(fit.status, ptp::Status::ok);
  const auto without = check_cases(flat, fit.coeffs);
  EXPECT_LE(without[4].overshoot_um, 4.0);
  EXPECT_LE(without[4].settle_ms, kCheckSettleMs);
}

// Another loop rate is one setting (Setup::set_period): the per-sample settings keep their
// meaning in time (the SMC's lambda in 1/s and its layer, the ILC's look-ahead, its cycle and the
// pre-roll, our FIR's window), the traces and the FRF follow the period, and the whole procedure
// runs: at 2 kHz the ILC designed from that FRF meets the targets by cycle 10 and P + FIR + SMC
// passes the base move.
TEST(Paper1LoopRate, TheProcedureAtTwoKilohertz) {
  paper1::Setup s;
  s.seeds = 2;
  const paper1::Setup at1k = s;
  s.set_period(0.5e-3);
  EXPECT_DOUBLE_EQ(s.plant.period, 0.5e-3);
  EXPECT_DOUBLE_EQ(s.smc.lambda_per_sample / s.period_s(), at1k.smc.lambda_per_sample / at1k.period_s());
  // in the layer the term is f_max (de + lambda e) / delta: the same U per count of error and per
  // count/s of error rate (de = T de/dt) at either rate
  EXPECT_DOUBLE_EQ(s.smc.f_max * s.smc.lambda_per_sample / s.smc.delta,
                   at1k.smc.f_max * at1k.smc.lambda_per_sample / at1k.smc.delta);
  EXPECT_DOUBLE_EQ(s.smc.f_max * s.period_s() / s.smc.delta,
                   at1k.smc.f_max * at1k.period_s() / at1k.smc.delta);
  EXPECT_EQ(s.ilc.tau_samples, 2 * at1k.ilc.tau_samples);
  EXPECT_DOUBLE_EQ(s.ilc.sample_rate_hz, 2000.0);
  EXPECT_EQ(s.cycle(), 2 * at1k.cycle());  // 160 ms
  EXPECT_EQ(s.pre_roll(), 2 * at1k.pre_roll());
  EXPECT_EQ(s.fir_n1, 2 * at1k.fir_n1);  // 10 ms / 8 ms
  EXPECT_EQ(s.fir_n2, 2 * at1k.fir_n2);
  EXPECT_DOUBLE_EQ(s.friction_band(), at1k.friction_band() / 2);  // the same rate in m/s

  const auto frf = stage_frf(s.plant);
  ASSERT_FALSE(frf.empty());
  EXPECT_GT(frf.back().freq_hz, 990.0);  // up to below the 2 kHz loop's Nyquist
  EXPECT_LT(frf.back().freq_hz, 1000.0);
  const auto c = design_ilc(s, frf);
  ASSERT_EQ(c.status, ptp::Status::ok);
  apply(s, c);
  const auto ilc = run_ilc<double>(s, {1});
  ASSERT_EQ(ilc.kept.size(), 1u);
  const Trace& tr = ilc.kept.front();
  EXPECT_DOUBLE_EQ(tr.period, 0.5e-3);
  EXPECT_DOUBLE_EQ(tr.t[1] - tr.t[0], 0.5e-3);
  const int met = first_meeting(ilc.cycles);
  EXPECT_GT(met, 0);
  EXPECT_LE(met, 10);

  // the learned signal is the learning window's (the same time as at 1 kHz: twice the samples)
  ASSERT_GT(s.ilc_window(), 0u);
  EXPECT_EQ(s.ilc_window(), s.samples(s.pre_roll_s + s.duration + 0.003) + s.samples(s.ilc_learn_after_s));
  ASSERT_EQ(ilc.xr_counts.size(), s.ilc_window());
  const auto fit = fit_ours_fir(s, ilc);
  ASSERT_EQ(fit.status, ptp::Status::ok);
  EXPECT_EQ(fit.coeffs.size(), s.fir_n1 + s.fir_n2 + 2);  // the FIR's, the tail's, the friction gain
  const auto base = check_cases(s, fit.coeffs)[0];
  EXPECT_FALSE(check_fails(base)) << base.overshoot_um << " um, " << base.settle_ms << " ms";
}

TEST(Paper1FirSmc, BaseMoveAndRobustnessCasesWithoutRetraining) {
  const paper1::Setup s;
  const auto c = our_fir();
  Moves base, c1, c3a, c3b;
  (void)base.add({0.02, 0.002, 0.015});
  (void)c1.add({0.02, 0.008, 0.025});
  for (int i = 0; i < 6; ++i) {
    (void)c3a.add({0.02 + 0.1 * i, (i % 2 == 0) ? 0.002 : -0.002, 0.015});
    (void)c3b.add({0.02 + 0.1 * i, 0.002, 0.015});
  }
  const auto b = worst_case(s, c, base, 0.2);
  EXPECT_LE(b.overshoot_um, 12.0);
  EXPECT_LE(b.settle_ms, 2.0);
  EXPECT_LE(worst_case(s, c, c1, 0.25).settle_ms, 5.0);
  EXPECT_LE(worst_case(s, c, c3a, 0.7).settle_ms, 5.0);
  EXPECT_LE(worst_case(s, c, c3b, 0.7).settle_ms, 5.0);
}

TEST(Paper1ScalarTypes, FloatDoubleAndFixedAgreeWithinOneCount) {
  paper1::Setup s;
  s.ilc_cycles = 10;
  const auto d = run_ilc<double>(s);
  const auto f = run_ilc<float>(s);
  const auto q = run_ilc<Q16>(s);
  const double count_um =
      kCount * 1e6 * (1 + 1e-9);  // one count (metrics are in um: allow rounding of the unit change)
  // From cycle 5 on (where the targets are judged) within one count; in the learning transient
  // (cycles 2-4, errors of 70-260 um) an LSB difference can flip one more count or stick-slip
  // event: within two counts there.
  for (std::size_t c = 0; c < d.cycles.size(); ++c) {
    const double bound = (c >= 4 ? 1 : 2) * count_um;
    for (const Metrics* o : {&f.cycles[c], &q.cycles[c]}) {
      EXPECT_NEAR(o->max_err_um, d.cycles[c].max_err_um, bound) << "cycle " << c + 1;
      EXPECT_NEAR(o->overshoot_um, d.cycles[c].overshoot_um, bound) << "cycle " << c + 1;
      EXPECT_NEAR(o->settle_ms, d.cycles[c].settle_ms, c >= 4 ? 0.0 : 1.0) << "cycle " << c + 1;
    }
  }
  const auto c = our_fir();
  Moves base;
  (void)base.add({0.02, 0.002, 0.015});
  const auto td = run_our_fir<double>(s, c, base, 0.2, 1);
  const auto tf = run_our_fir<float>(s, c, base, 0.2, 1);
  const auto tq = run_our_fir<Q16>(s, c, base, 0.2, 1);
  for (std::size_t k = 0; k < td.x.size(); ++k) {
    EXPECT_NEAR(tf.x[k], td.x[k], kCount * 1.0001) << k;
    EXPECT_NEAR(tq.x[k], td.x[k], kCount * 1.0001) << k;
  }
}

}  // namespace
