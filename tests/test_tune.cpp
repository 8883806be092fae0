// SPDX-License-Identifier: MIT
// ptp_tune on CSV logs generated from the simulated plants: the recovered parameters against the
// known ones; malformed CSV gets a line/column message, a non-zero exit and no output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <ptp/axis/reference.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/friction_feedforward.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/ripple_feedforward.hpp>
#include <ptp/runtime/log_frame.hpp>
#include <ptp/sim/frf.hpp>
#include <ptp/sim/random.hpp>
#include "../examples/common/frf_experiment.hpp"
#include "../examples/paper1/scenario.hpp"
#include "../examples/paper2/scenario.hpp"
#include "../examples/tune/tune_lib.hpp"

namespace {

namespace fs = std::filesystem;

// One directory per test: ctest runs the tests of this file in parallel, and two of them writing
// the same step.csv raced (one read a file the other was rewriting).
fs::path tmp(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / "ptp_tune_test" /
                     (std::string(info->test_suite_name()) + "." + info->name());
  fs::create_directories(d);
  return d / name;
}

tune::Table read_ok(const fs::path& p, const std::vector<std::string>& req) {
  tune::Table t;
  std::string err;
  EXPECT_TRUE(tune::read_csv(p.string(), req, t, err)) << err;
  return t;
}

// An open-loop record of the X ball screw (or another): 2 A for 150 ms, then the drive cut.
fs::path write_step_record(
    const ptp::sim::BallScrewParams& screw = paper2::axis_params(true, paper2::Friction::lugre),
    const std::string& name = "step.csv") {
  const fs::path p = tmp(name);
  std::ofstream o(p);
  o << "t_s,current_A,position_um,motor_um\n";
  ptp::sim::BallScrew b;
  EXPECT_EQ(b.set_params(screw), ptp::Status::ok);
  for (int k = 0; k < 5000; ++k) {
    const double i = (k >= 10 && k < 760) ? 2.0 : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "%.6f,%.1f,%.6f,%.6f\n", k * 2e-4, i, b.laser() * 1e6,
                  b.motor_position_measured() * 1e6);
    o << line;
    (void)b.step(i);
  }
  return p;
}

// On the softer nut (stiffness x0.1: an 80 Hz mode, damping 0.13) the step's deflection shows no
// mode, so step IV gives no notch; with the FRF measured on the axis (ptp_tune frf on a PD loop's
// excitation log with a slow motion) the notch is its resonance, within 3 % of the true mode.
TEST(TuneNct, TheNotchFromAMeasuredFrfWhereTheStepSeesNone) {
  auto screw = paper2::axis_params(true, paper2::Friction::lugre);
  screw.stiffness *= 0.1;
  const fs::path step = write_step_record(screw, "soft_step.csv");
  const auto plain = tune::tune_nct(read_ok(step, {"t_s", "current_A", "position_um"}), 50.0);
  ASSERT_TRUE(plain.error.empty()) << plain.error;
  EXPECT_FALSE(plain.mode_error.empty() && plain.notch_hz > 0.0 &&
               std::fabs(plain.notch_hz / screw.nut_mode_hz() - 1.0) < 0.03)
      << "step IV found the mode itself (" << plain.notch_hz
      << " Hz): this test needs a stage where it does not";
  const auto rec = host::screw_experiment(screw, 13000.0, 300.0,
                                          {.amplitude = 0.2,
                                           .sample_rate_hz = 5000.0,
                                           .prbs_order = 17,
                                           .repeats = 0,
                                           .motion_counts_per_s = 0.002 / 1.24e-9},
                                          20.0);
  const fs::path log = tmp("soft_frf_log.csv"), frf = tmp("soft_frf.csv"), hdr = tmp("soft_nct.hpp"),
                 err = tmp("e.txt");
  {
    std::ofstream o(log);
    o.precision(10);
    o << "excitation,command,position\n";
    for (std::size_t k = 0; k < rec.excitation.size(); ++k)
      o << rec.excitation[k] << "," << rec.command[k] << "," << rec.position[k] * 1e6 << "\n";
  }
  fs::remove(hdr);  // a run before this one left it
  const std::string tune = std::string(PTP_TUNE_EXE);
  ASSERT_EQ(std::system((tune + " frf --in " + log.string() + " --out " + frf.string() +
                         " --period 0.0002 --segment 8192 --skip-s 1 --f-min 20 --f-max 2000 --per-decade 100"
                         " > /dev/null 2>&1")
                            .c_str()),
            0);
  // the notch from the FRF needs the micro-dynamic range given (the step has no swing to size it)
  const std::string nct =
      tune + " nct --in " + step.string() + " --out " + hdr.string() + " --frf " + frf.string();
  const int without = std::system((nct + " > /dev/null 2> " + err.string()).c_str());
  EXPECT_EQ(WEXITSTATUS(without), 2);
  EXPECT_FALSE(fs::exists(hdr));
  ASSERT_EQ(std::system((nct + " --d-micro-um 0.5 > /dev/null 2>&1").c_str()), 0);
  std::ifstream h(hdr);
  const std::string text((std::istreambuf_iterator<char>(h)), {});
  const auto at = text.find("kNotchHz = ");
  ASSERT_NE(at, std::string::npos) << text;
  const double notch = std::atof(text.c_str() + at + 11);
  EXPECT_NEAR(notch / screw.nut_mode_hz(), 1.0, 0.03) << notch << " Hz against " << screw.nut_mode_hz();
  EXPECT_NE(text.find("the measured FRF's resonance"), std::string::npos);
  EXPECT_NE(text.find("kDMicroUm = 0.5"), std::string::npos) << text;
  std::printf("soft nut: step IV %g Hz (%s), the measured FRF's %g Hz, true %g Hz\n", plain.notch_hz,
              plain.mode_error.c_str(), notch, screw.nut_mode_hz());
}

TEST(TuneNct, RecoversTheNctKAndTheNutMode) {
  const auto t = read_ok(write_step_record(), {"t_s", "current_A", "position_um"});
  const auto r = tune::tune_nct(t, 50.0);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_NEAR(r.period_ms, 0.2, 1e-9);
  EXPECT_NEAR(r.notch_hz, 255.0, 10.0);  // the X nut mode (eigenvalues: 255 Hz)
  EXPECT_GT(r.d_micro_um, 0.0);
  EXPECT_NEAR(r.nct.alpha, 0.05, 1e-12);
  EXPECT_GT(r.top_speed, 30.0);  // exceeds the fastest reference rate of paper 2 (31.4 mm/s)
  // eq. 1's K against the model: steady speed per amp = (Km - Tc/i) r / Csd ... within 30 %
  const auto p = ptp::sim::BallScrewParams::x_axis();
  const double k_model = (p.torque_constant - p.friction.coulomb / 2.0) / p.motor_viscous * p.screw_radius() *
                         1e3;  // um/ms per A
  EXPECT_NEAR(r.K, k_model, 0.3 * k_model);
  // the same NCT as the demo's design procedure builds from the same kind of record
  for (std::size_t i = 1; i < tune::kNctPoints; ++i) ASSERT_GE(r.nct.rate[i], r.nct.rate[i - 1]);
}

TEST(TunePi, UltimateGainFromASweepMatchesTheBisection) {
  const paper2::Design d = paper2::run_design(paper2::Friction::lugre);
  // log a sweep on the simulated X axis: P-only NCTF, 20 um step, current peak-to-peak at the end
  const fs::path p = tmp("sweep.csv");
  {
    std::ofstream o(p);
    o << "kp,current_pp_A\n";
    for (double kp = 1.0; kp < 60.0; kp *= 1.05) {
      ptp::sim::BallScrew b;
      (void)b.set_params(paper2::axis_params(false, paper2::Friction::lugre));
      ptp::NctfController<double, paper2::kNct> c;
      ptp::NctfControllerParams<paper2::kNct> np;
      np.nct = d.params.nct;
      np.pi = {.kp = kp, .ki_per_s = 0.0, .output_limit = 6.0, .sample_rate_hz = 5000.0};
      (void)c.set_params(np);
      paper2::EncoderVelocity ev;
      double lo = 1e9, hi = -1e9;
      for (int k = 0; k < 5000; ++k) {
        const double u = c.step(20.0 - b.laser() * 1e6, 0.0, ev.step(b.motor_position_measured() * 1e6));
        (void)b.step(u);
        if (k >= 4500) {
          lo = std::min(lo, u);
          hi = std::max(hi, u);
        }
      }
      o << kp << "," << hi - lo << "\n";
    }
  }
  const auto r = tune::tune_pi(read_ok(p, {"kp", "current_pp_A"}), d.K, 50.0, 2.0, 4.0, 6.0);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_NEAR(r.kpu, d.kpu_y[0], 0.06 * d.kpu_y[0]);  // the sweep's 5 % steps against the bisection
  EXPECT_NEAR(r.gains.kp, r.kpu / 4.0, 1e-12);
  EXPECT_EQ(r.gains.status, ptp::Status::ok);
}

// Several sweeps in one file (the board sweeps X and Y in the macro and the micro range): each run
// gets its own ultimate gain from its own rows, in any order; the smallest counts. A run that never
// oscillates is an error, not silently ignored: its ultimate gain could be the smallest.
TEST(TunePi, RunsAreSweptSeparatelyAndTheSmallestUltimateGainCounts) {
  const fs::path p = tmp("runs.csv");
  {
    std::ofstream o(p);
    o << "run,kp,current_pp_A\n";
    // run 0 oscillates from 20, run 1 from 12; rows shuffled, a bisection's order
    for (const double kp : {32.0, 16.0, 24.0, 20.0, 18.0, 19.0})
      o << "0," << kp << "," << (kp >= 20 ? 8 : 0.5) << "\n";
    for (const double kp : {8.0, 16.0, 12.0, 10.0, 11.0})
      o << "1," << kp << "," << (kp >= 12 ? 12 : 0.1) << "\n";
  }
  const auto r = tune::tune_pi(read_ok(p, {"kp", "current_pp_A"}), 49.2, 50.0, 2.0, 4.0, 6.0);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_DOUBLE_EQ(r.runs[0].kpu, std::sqrt(19.0 * 20.0));
  EXPECT_DOUBLE_EQ(r.runs[1].kpu, std::sqrt(11.0 * 12.0));
  EXPECT_DOUBLE_EQ(r.kpu, std::sqrt(11.0 * 12.0));
  {
    std::ofstream o(p, std::ios::app);
    o << "2,5,0.1\n2,50,0.2\n";  // run 2 stays stable up to 50
  }
  const auto bad = tune::tune_pi(read_ok(p, {"kp", "current_pp_A"}), 49.2, 50.0, 2.0, 4.0, 6.0);
  EXPECT_NE(bad.error.find("run 2 never oscillates"), std::string::npos) << bad.error;
}

TEST(TuneIlc, FindsTheDesignOfDocsPaper1FromTheStageFrf) {
  const fs::path p = tmp("frf.csv");
  const paper1::Setup s;
  {
    std::ofstream o(p);
    o.precision(17);
    o << "freq_hz,magnitude,phase_rad\n";
    for (double f = 1.0; f < 500.0; f += 1.0) {
      const auto g = ptp::sim::linear_stage_frf(s.plant, f);
      o << f << "," << g.magnitude * paper1::kU / paper1::kCount << "," << g.phase_rad << "\n";
    }
  }
  const auto r = tune::tune_ilc(read_ok(p, {"freq_hz", "magnitude", "phase_rad"}), s.kp_units(), 1e-3, 10);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_NEAR(r.unity_hz, 46.5, 1.5);               // ptp_paper1: Kp|G| = 1 at 46.5 Hz
  EXPECT_NEAR(r.best.k / s.kp_units(), 1.0, 0.05);  // eq. 11 at low frequency: k = Kp
  EXPECT_GE(r.best.tau, 3);
  EXPECT_LE(r.best.tau, 7);
  EXPECT_LT(r.best.factor_low, 0.05);
  for (const auto& row : r.rows) EXPECT_LE(row.band9, r.best.band9);  // the widest exact band
}

// A measured FRF on a sine sweep's linear grid (0.5 Hz steps, as the paper 1 demo's) with two points
// left out: 1 Hz, below the cycle's lowest frequency (7.4 Hz for 135 ms), which the design does not
// need, and 100 Hz inside the learning band, a hole of 1 % between its neighbours. Neither is a hole
// that stops the design: the grid's own low-frequency spacing (0.5 -> 1.5 Hz) is not one either.
TEST(TuneIlc, HolesOnlyWhereTheCycleNeedsTheFrf) {
  const fs::path p = tmp("frf_gaps.csv"), h = tmp("gaps.hpp"), rep = tmp("gaps.md");
  fs::remove(h);
  const paper1::Setup s;
  {
    std::ofstream o(p);
    o.precision(17);
    o << "freq_hz,magnitude,phase_rad,coherence\n";
    for (const auto& g : paper1::stage_frf(s.plant))
      o << g.freq_hz << "," << g.magnitude << "," << g.phase_rad << ","
        << (g.freq_hz == 1.0 || g.freq_hz == 100.0 ? 0.5 : 0.99) << "\n";
  }
  ASSERT_EQ(
      std::system((std::string(PTP_TUNE_EXE) + " ilc --in " + p.string() + " --out " + h.string() +
                   " --report " + rep.string() + " --kp 3.2768 --move 4000 --move-s 0.015 > /dev/null 2>&1")
                      .c_str()),
      0);
  EXPECT_TRUE(fs::exists(h));
  std::ifstream r(rep);
  const std::string report((std::istreambuf_iterator<char>(r)), {});
  EXPECT_NE(report.find("1 point(s) left out lie below the cycle's lowest frequency"), std::string::npos)
      << report;
  EXPECT_NE(report.find("holds 1 point(s) left out; the design interpolates"), std::string::npos) << report;
}

// With the move: choose_ilc's design, the same as ptp_paper1's "from the FRF" row (design_ilc).
TEST(TuneIlc, ChoosesTheDesignForAMove) {
  const fs::path p = tmp("frf.csv");
  const paper1::Setup s;
  const auto frf = paper1::stage_frf(s.plant);
  {
    std::ofstream o(p);
    o.precision(17);
    o << "freq_hz,magnitude,phase_rad\n";
    for (const auto& g : frf) o << g.freq_hz << "," << g.magnitude << "," << g.phase_rad << "\n";
  }
  const tune::IlcMove mv{.distance = s.distance / paper1::kCount,
                         .duration_s = s.duration,
                         .pre_roll_s = s.pre_roll_s,
                         .cycle_s = s.cycle_s};
  const auto r =
      tune::tune_ilc(read_ok(p, {"freq_hz", "magnitude", "phase_rad"}), s.kp_units(), 1e-3, 10, &mv);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(r.has_choice);
  const auto demo = paper1::design_ilc(s, frf);
  EXPECT_EQ(r.choice.tau_samples, demo.tau_samples);
  EXPECT_NEAR(r.choice.k, demo.k, 1e-9);
  EXPECT_NEAR(r.choice.cutoff_hz, demo.cutoff_hz, 1e-9);
  EXPECT_EQ(r.choice.sections, demo.sections);
  EXPECT_EQ(r.cycle_samples, s.cycle());                                      // the demo's 160 ms cycle
  EXPECT_NEAR(r.choice.p_only_max, demo.p_only_max, 1e-9 * demo.p_only_max);  // so the same prediction
  // the warm start (40 cycles on the FRF's model, the default) is the demo's for the same design
  ASSERT_EQ(r.warm.size(), s.cycle());
  paper1::Setup warm = s;
  paper1::apply(warm, demo);
  warm.ilc_warm_cycles = 40;
  std::array<double, paper1::kIlcCapacity> v0{};
  ASSERT_EQ(paper1::ilc_warm_start(warm, v0), ptp::Status::ok);
  for (std::size_t k = 0; k < r.warm.size(); ++k) EXPECT_NEAR(r.warm[k], v0[k], 1e-6 * 6000.0) << k;
  const auto table = read_ok(p, {"freq_hz", "magnitude", "phase_rad"});
  tune::IlcMove rest = mv;
  rest.cycle_s = 0;  // pre-roll + move + 100 ms of rest
  const auto d = tune::tune_ilc(table, s.kp_units(), 1e-3, 10, &rest);
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.cycle_samples, 135u);
  EXPECT_NE(d.choice.p_only_max, r.choice.p_only_max);  // a different cycle, a different prediction
  const tune::IlcMove none{.distance = 0.0, .duration_s = 0.015};
  EXPECT_FALSE(tune::tune_ilc(table, s.kp_units(), 1e-3, 10, &none).error.empty());
  tune::IlcMove short_cycle = mv;
  short_cycle.cycle_s = 0.030;  // ends before the move has settled
  EXPECT_FALSE(tune::tune_ilc(table, s.kp_units(), 1e-3, 10, &short_cycle).error.empty());
  tune::IlcMove long_cycle = mv;
  long_cycle.cycle_s = 1.1;  // 1100 samples
  EXPECT_FALSE(tune::tune_ilc(table, s.kp_units(), 1e-3, 10, &long_cycle).error.empty());
}

TEST(TuneFir, ReproducesTable2FromALoggedCycle) {
  paper1::Setup s;
  const auto ilc = paper1::run_ilc<double>(s);
  const fs::path p = tmp("cycle.csv");
  {
    std::ofstream o(p);
    o.precision(17);  // the log at full precision: the fit must equal the demo's
    o << "xr,vhat\n";
    for (std::size_t k = 0; k < ilc.xr_counts.size(); ++k)
      o << ilc.xr_counts[k] << "," << ilc.vhat_units[k] << "\n";
  }
  const auto r = tune::tune_fir(read_ok(p, {"xr", "vhat"}), 3, 6, 4, 20, 40);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.ssd.size(), 7u);
  // the demo's Table 2 (same fit, same window)
  const double want[7] = {
      paper1::fit_position_fir_window<3, 0>(ilc.xr_counts, ilc.vhat_units, 20, 40, false).ssd,
      paper1::fit_position_fir_window<3, 1>(ilc.xr_counts, ilc.vhat_units, 20, 40, false).ssd,
      paper1::fit_position_fir_window<3, 2>(ilc.xr_counts, ilc.vhat_units, 20, 40, false).ssd,
      paper1::fit_position_fir_window<3, 3>(ilc.xr_counts, ilc.vhat_units, 20, 40, false).ssd,
      paper1::fit_position_fir_window<3, 4>(ilc.xr_counts, ilc.vhat_units, 20, 40, false).ssd,
      paper1::fit_position_fir_window<3, 5>(ilc.xr_counts, ilc.vhat_units, 20, 40, false).ssd,
      paper1::fit_position_fir_window<3, 6>(ilc.xr_counts, ilc.vhat_units, 20, 40, false).ssd};
  for (int i = 0; i < 7; ++i)
    EXPECT_NEAR(r.ssd[static_cast<std::size_t>(i)].second, want[i], 1e-6 * want[i] + 1e-3) << i;
  EXPECT_EQ(r.n2, 4);
  double sum = 0;
  for (double w : r.w) sum += w;
  EXPECT_NEAR(sum, 0.0, 1e-9);  // eq. 16
}

// With a second move's cycle: every (n1, n2) is fitted on the first and scored on the second, the
// held-out SSD is the demo's (ptp_paper1's held-out row of Table 2), and the choice is its least.
TEST(TuneFir, ChoosesN1AndN2OnAHeldOutMove) {
  paper1::Setup s;
  const auto base = paper1::run_ilc<double>(s);
  const auto held = paper1::run_held_out_ilc(s);
  const auto write = [](const fs::path& p, const paper1::IlcResult<double>& r) {
    std::ofstream o(p);
    o.precision(17);
    o << "xr,vhat\n";
    for (std::size_t k = 0; k < r.xr_counts.size(); ++k)
      o << r.xr_counts[k] << "," << r.vhat_units[k] << "\n";
  };
  const fs::path pf = tmp("fit.csv"), pv = tmp("held.csv");
  write(pf, base);
  write(pv, held);
  const auto [k1, kl] = paper1::remark7_window(s, s.duration);
  const auto [vk1, vkl] = paper1::remark7_window(s, paper1::kHeldOutDuration);
  const auto ft = read_ok(pf, {"xr", "vhat"}), vt = read_ok(pv, {"xr", "vhat"});
  const auto r = tune::tune_fir(ft, 2, 6, -1, static_cast<long>(k1), static_cast<long>(kl), &vt,
                                static_cast<long>(vk1), static_cast<long>(vkl), 4);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(r.validated);
  ASSERT_EQ(r.rows.size(), 3u * 7u);  // n1 = 2..4, n2 = 0..6
  double best = 1e300;
  for (const auto& row : r.rows) {
    ASSERT_GE(row.held_out, 0.0);
    best = std::min(best, row.held_out);
    if (row.n1 == 3 && row.n2 == 4) {
      const auto f = paper1::fit_position_fir_window<3, 4>(base.xr_counts, base.vhat_units, k1, kl, true);
      EXPECT_NEAR(row.held_out,
                  paper1::position_fir_ssd(f.coeffs, 3, held.xr_counts, held.vhat_units, vk1, vkl),
                  1e-6 * row.held_out);
    }
  }
  for (const auto& row : r.rows) {
    if (row.n1 == r.n1 && row.n2 == r.n2) {
      EXPECT_EQ(row.held_out, best);
    }
  }
  EXPECT_EQ(r.w.size(), static_cast<std::size_t>(r.n1 + r.n2));
  // a validation window too short for the taps is an error, not a choice
  EXPECT_FALSE(tune::tune_fir(ft, 3, 6, -1, 20, 40, &vt, 0, 3).error.empty());
}

// --- malformed CSV ------------------------------------------------------------------------------
std::string error_of(const std::string& content, const std::vector<std::string>& req) {
  const fs::path p = tmp("bad.csv");
  std::ofstream(p) << content;
  tune::Table t;
  std::string err;
  EXPECT_FALSE(tune::read_csv(p.string(), req, t, err));
  return err;
}

TEST(TuneCsv, MalformedFilesNameTheLineAndColumn) {
  EXPECT_NE(error_of("a,b\n1,2\n3,x\n", {"a", "b"}).find(":3:3:"), std::string::npos);  // non-numeric cell
  EXPECT_NE(error_of("a,b\n1,2\n3\n", {"a", "b"}).find(":3:1: 1 fields"), std::string::npos);  // ragged row
  EXPECT_NE(error_of("a,b\n1,2\n", {"a", "c"}).find("missing column 'c'"), std::string::npos);
  EXPECT_NE(error_of("", {"a"}).find("no header"), std::string::npos);
  EXPECT_NE(error_of("a\n", {"a"}).find("no data rows"), std::string::npos);
  EXPECT_NE(error_of("a,b\n1,nan\n", {"a"}).find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("a,,c\n1,2,3\n", {"a"}).find(":1:3: empty column name"), std::string::npos);
  // comments and blank lines are fine
  tune::Table t;
  std::string err;
  const fs::path ok = tmp("ok.csv");
  std::ofstream(ok) << "# a comment\n\na , b\n 1, 2\n\n3,4\n";
  ASSERT_TRUE(tune::read_csv(ok.string(), {"a", "b"}, t, err)) << err;
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.col("b")[1], 4.0);
}

TEST(TuneCli, MalformedInputExitsNonZeroAndWritesNothing) {
  const fs::path bad = tmp("cli_bad.csv"), out = tmp("cli_out.hpp");
  std::ofstream(bad) << "xr,vhat\n1,2\n3,oops\n";
  fs::remove(out);
  const std::string cmd = std::string(PTP_TUNE_EXE) + " fir --in " + bad.string() + " --out " + out.string() +
                          " > " + tmp("cli.log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_NE(rc, 0);
  EXPECT_FALSE(fs::exists(out));
  std::ifstream log(tmp("cli.log"));
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  EXPECT_NE(text.find(":3:3:"), std::string::npos) << text;
  // and --help works for every subcommand
  for (const char* sub : {"nct", "pi", "ilc", "fir", "ff"})
    EXPECT_EQ(std::system((std::string(PTP_TUNE_EXE) + " " + sub + " --help > /dev/null").c_str()), 0) << sub;
}

TEST(TuneCli, WritesAnIncludableHeader) {
  const fs::path in = write_step_record(), out = tmp("nct_params.hpp"), rep = tmp("nct_report.md");
  const std::string cmd = std::string(PTP_TUNE_EXE) + " nct --in " + in.string() + " --out " + out.string() +
                          " --report " + rep.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_TRUE(fs::exists(out));
  ASSERT_TRUE(fs::exists(rep));
  // a program that includes it builds with the strict flags and the parameters are accepted
  const fs::path main_cpp = tmp("use_nct.cpp"), exe = tmp("use_nct");
  // and configures the block at compile time the same as at run time
  std::ofstream(main_cpp)
      << "#include \"" << out.string() << "\"\n#include <ptp/paper2/nct_table.hpp>\n"
      << "#include <ptp/core/compile_time.hpp>\n"
      << "constinit auto g = ptp::make_configured<ptp::NctTable<float, 256>>(kNct);\n"
      << "int main() { ptp::NctTable<float, 256> t; if (!ptp::is_ok(t.set_params(kNct)) || "
         "kNotchHz <= 200) return 1;\n"
      << "  for (float e = -500; e < 500; e += 0.37f) if (t.rate(e) != g.rate(e)) return 2;\n"
      << "  return 0; }\n";
  const std::string cc = std::string(PTP_CXX) + " -std=c++20 -Wall -Wextra -Wconversion -Werror -I" +
                         PTP_INCLUDE + " " + main_cpp.string() + " -o " + exe.string();
  ASSERT_EQ(std::system(cc.c_str()), 0);
  EXPECT_EQ(std::system(exe.string().c_str()), 0);
}

// ptp_tune fir: the header gives sum |w| and what a Q15 build can do with the weights. The
// learned signal is a sum of the reference's increments g_j (x_r(k+o_j+1) - x_r(k+o_j)) at
// o = -1, 1, 3, which the fit (n1 = 2, n2 = 4) finds as weights +-g_j on all six taps:
// sum |w| = 2 sum |g_j|. A tap the signal leaves near zero is one Q15 cannot hold (it rounds to 0).
TEST(TuneCli, TheFirHeaderSaysWhatQ15DoesWithTheWeights) {
  const auto header_for = [](std::vector<double> g, const std::string& name) {
    const fs::path in = tmp(name + ".csv"), out = tmp(name + ".hpp");
    {
      std::ofstream o(in);
      o.precision(17);
      o << "xr,vhat\n";
      const auto xr = [](int k) { return 1000.0 / (1.0 + std::exp(-0.25 * (k - 40))); };  // a smooth move
      for (int k = 0; k < 100; ++k) {
        double v = 0.0;
        for (std::size_t j = 0; j < g.size(); ++j) {
          const int at = k - 1 + 2 * static_cast<int>(j);  // increments at k - 1, k + 1, k + 3
          v += g[j] * (xr(at + 1) - xr(at));
        }
        o << xr(k) << "," << v << "\n";
      }
    }
    const std::string cmd = std::string(PTP_TUNE_EXE) + " fir --in " + in.string() + " --out " +
                            out.string() + " --n1 2 --n2 4 --from 10 --to 80 > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream f(out);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  // the printed sum against the sum of the header's own weights (kFirW, printed to 10 digits)
  const auto expect_l1_of_weights = [](const std::string& h, double about) {
    const std::size_t at = h.find("sum |w| = "), w = h.find("kFirW[] = {");
    ASSERT_NE(at, std::string::npos) << h;
    ASSERT_NE(w, std::string::npos) << h;
    double sum = 0.0;
    for (std::size_t i = w + 11; h[i] != '}';) {
      std::size_t used = 0;
      sum += std::fabs(std::stod(h.substr(i), &used));
      i += used;
      if (h[i] == ',') i += 2;
    }
    EXPECT_NEAR(std::stod(h.substr(at + 10)), sum, 1e-8 * sum);
    EXPECT_NEAR(sum, about, 0.01 * about);
  };
  const std::string light = header_for({0.1, 0.1, 0.1}, "fir_light"),
                    heavy = header_for({0.45, 0.45, 0.45}, "fir_heavy"),
                    beyond = header_for({2.0, 0.1, 0.1}, "fir_beyond");
  expect_l1_of_weights(light, 0.6);
  EXPECT_NE(light.find("ptp::FirSum::narrow> takes these weights"), std::string::npos) << light;
  expect_l1_of_weights(heavy, 2.7);  // every weight within Q15, their sum past the bound
  EXPECT_NE(heavy.find("keep the default FirSum::by_weights"), std::string::npos) << heavy;
  expect_l1_of_weights(beyond, 4.4);  // a weight of 2
  EXPECT_NE(beyond.find("a weight Q15 cannot hold"), std::string::npos) << beyond;
}

// ptp_tune ff on two cycles whose learned signal is our feedforward with known coefficients
// (FirIncrement<10, 8> + OnePoleTail + FrictionFeedforward, run as the loop runs them): with the
// second move of another speed the fit recovers all of them, the friction gain included; from
// the first cycle alone the FIR absorbs the friction and misses the second move.
struct FfTruth {
  std::array<double, 18> c{0.4,  -1.2, 1.5, -0.8, 0.1, 0.6, 0.9,  0.5,  0.05,
                           -0.4, -0.5, 0.3, 2.4,  3.7, 2.5, -0.6, -3.4, 1.8};
  double pole = std::exp(-50.0 * 1e-3), tail = 1.1, friction = 23.0, band = 1.0;
};
/// A thrust ripple over a pitch of 32000 (16 mm in 0.5 um counts): g_a = 0.25 + 0.5 sin, g_v = 0.05 cos.
ptp::RippleFeedforwardParams<64> ff_ripple() {
  ptp::RippleFeedforwardParams<64> p{};
  p.pitch_counts = 32000.0;
  for (std::size_t i = 0; i < 64; ++i) {
    const double th = 2.0 * 3.141592653589793 * static_cast<double>(i) / 64.0;
    p.accel_gain[i] = 0.25 + 0.5 * std::sin(th);
    p.rate_gain[i] = 0.05 * std::cos(th);
  }
  return p;
}
tune::Table ff_cycle(const FfTruth& f, double distance, double duration_samples, double at = 0.0,
                     bool ripple = false) {
  tune::Table t;
  t.names = {"xr", "vhat"};
  t.cols.resize(2);
  const ptp::Poly5Move mv{20.0, distance, duration_samples};  // in samples
  const auto xr = [&](long k) { return at + mv.at(static_cast<double>(std::clamp(k, 0L, 159L))).x; };
  ptp::RippleFeedforward<double, 64, 1> rf;
  EXPECT_EQ(rf.set_params(ripple ? ff_ripple() : ptp::RippleFeedforwardParams<64>{.pitch_counts = 65536.0}),
            ptp::Status::ok);
  ptp::FirIncrement<double, 10, 8> fir;
  ptp::OnePoleTail<double> tail;
  ptp::FrictionFeedforward<double, 1> fr;
  ptp::FirIncrementParams<18> fp{};
  fp.c = f.c;
  EXPECT_EQ(fir.set_params(fp), ptp::Status::ok);
  EXPECT_EQ(tail.set_params({.pole = f.pole, .gain = f.tail}), ptp::Status::ok);
  EXPECT_EQ(fr.set_params({.pole = f.pole, .gain = f.friction, .rate_band = f.band}), ptp::Status::ok);
  ptp::LookaheadQueue<double, 11, 8> q;
  const auto at_k = [&](long k) { return ptp::Position::from_double(xr(k)); };
  q.prime(at_k(0));
  for (long j = 1; j <= 8; ++j) (void)q.push(at_k(j));
  for (long k = 0; k < 160; ++k) {
    if (k > 0) (void)q.push(at_k(k + 8));
    t.cols[0].push_back(xr(k));
    t.cols[1].push_back(fir.step(q) + tail.step(q) + fr.step(q) + rf.step(q));
  }
  return t;
}
TEST(TuneFf, RecoversTheFrictionTermFromTwoSpeeds) {
  const FfTruth f;
  const tune::Table base = ff_cycle(f, 4000.0, 15.0), fast = ff_cycle(f, 12000.0, 25.0);
  const auto both = tune::tune_ff(base, &fast, nullptr, 10, 8, f.pole, f.band, 1e-12);
  ASSERT_TRUE(both.error.empty()) << both.error;
  EXPECT_TRUE(both.friction);
  // the normal equations (20 columns, two smooth moves) lose digits: 2e-6 relative at worst here
  for (std::size_t i = 0; i < 18; ++i) EXPECT_NEAR(both.c[i], f.c[i], 1e-4) << i;
  EXPECT_NEAR(both.tail_gain, f.tail, 1e-4);
  EXPECT_NEAR(both.friction_gain, f.friction, 1e-3);
  EXPECT_LT(both.ssd + both.ssd_also, 1e-8);

  // one cycle: no friction term; scored on the fast move, it misses by far more
  const auto one = tune::tune_ff(base, nullptr, &fast, 10, 8, f.pole, f.band, 1e-12);
  ASSERT_TRUE(one.error.empty()) << one.error;
  EXPECT_FALSE(one.friction);
  EXPECT_EQ(one.friction_gain, 0.0);
  const auto scored = tune::tune_ff(base, &fast, &fast, 10, 8, f.pole, f.band, 1e-12);
  EXPECT_GT(one.held_out, 1e4 * std::max(scored.held_out, 1e-9));
  EXPECT_GT(one.held_out, 100.0);

  // a second move of the same speed cannot separate the friction from the rest; without the tail's
  // pole there is no friction term
  const tune::Table same = ff_cycle(f, 4000.0, 15.0);
  EXPECT_NE(tune::tune_ff(base, &same, nullptr, 10, 8, f.pole, f.band, 1e-12).error.find("another speed"),
            std::string::npos);
  EXPECT_NE(tune::tune_ff(base, &fast, nullptr, 10, 8, 0.0, f.band, 1e-12).error.find("tail"),
            std::string::npos);
}

// With the move learned at four places over the pitch (the same move, the logs' own positions),
// the ripple table is fitted with the FIR and the friction term: its first harmonic is the
// stage's to 0.1 %, and the friction gain is not biased by the ripple.
TEST(TuneFf, FitsTheRippleTableFromFourPlaces) {
  const FfTruth f;
  std::vector<tune::Table> at;
  for (double x0 : {0.0, 8000.0, 16000.0, 24000.0}) at.push_back(ff_cycle(f, 4000.0, 15.0, x0, true));
  const tune::Table fast = ff_cycle(f, 12000.0, 25.0, 0.0, true);
  const std::vector<const tune::Table*> places{&at[1], &at[2], &at[3]};
  const auto r = tune::tune_ff(at[0], &fast, nullptr, 10, 8, f.pole, f.band, 1e-9, places, 32000.0);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(r.ripple);
  std::printf(
      "friction gain %.3f (true 23); ripple: g_a +- %.4f (true 0.5), g_v +- %.4f (true 0.05); SSD over the "
      "places %.3g with the "
      "table, %.3g without\n",
      r.friction_gain, r.ripple_accel_amplitude, r.ripple_rate_amplitude, r.ssd_places, r.ssd_places_without);
  EXPECT_NEAR(r.ripple_accel_amplitude, 0.5, 0.005);
  EXPECT_NEAR(r.ripple_rate_amplitude, 0.05, 0.001);
  // fitted together, the FIR, the friction term and the table each take their own share: the
  // friction gain is the stage's to 0.2 % (fitted before the table, the fast move's ripple gave 16)
  // and the table leaves a millionth of what the blocks before it leave at the places (fitted
  // after the FIR, which had taken the first place's ripple as a pattern in time: a tenth)
  EXPECT_NEAR(r.friction_gain, 23.0, 0.05);
  EXPECT_LT(r.ssd_places, 1e-4 * r.ssd_places_without);
  // without places there is no table; a pitch is required with them
  EXPECT_FALSE(tune::tune_ff(at[0], &fast, nullptr, 10, 8, f.pole, f.band, 1e-9).ripple);
  EXPECT_NE(
      tune::tune_ff(at[0], &fast, nullptr, 10, 8, f.pole, f.band, 1e-9, places, 0.0).error.find("pitch"),
      std::string::npos);
}

// The CLI writes a header that a program includes to configure the four blocks.
TEST(TuneCli, TheFfHeaderConfiguresOurFeedforward) {
  const FfTruth f;
  const auto write = [](const tune::Table& t, const fs::path& p) {
    std::ofstream o(p);
    o.precision(17);
    o << "xr,vhat\n";
    for (std::size_t k = 0; k < t.rows(); ++k) o << t.cols[0][k] << "," << t.cols[1][k] << "\n";
  };
  const fs::path a = tmp("base.csv"), b = tmp("fast.csv"), p1 = tmp("at8000.csv"), p2 = tmp("at16000.csv"),
                 out = tmp("ff.hpp"), main_cpp = tmp("use_ff.cpp"), exe = tmp("use_ff");
  write(ff_cycle(f, 4000.0, 15.0), a);
  write(ff_cycle(f, 12000.0, 25.0), b);
  write(ff_cycle(f, 4000.0, 15.0, 8000.0), p1);
  write(ff_cycle(f, 4000.0, 15.0, 16000.0), p2);
  const std::string cmd = std::string(PTP_TUNE_EXE) + " ff --in " + a.string() + " --also " + b.string() +
                          " --places " + p1.string() + "," + p2.string() + " --ripple-pitch 32000 --out " +
                          out.string() + " --ridge 1e-12 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ofstream(main_cpp)
      << "#include \"" << out.string() << "\"\n"
      << "#include <cmath>\n"
      << "int main() {\n"
      << "  ptp::FirIncrement<float, kFfN1, kFfN2> fir; ptp::OnePoleTail<float> tail;\n"
      << "  ptp::FrictionFeedforward<float, 1> fr; ptp::RippleFeedforward<float, 64, 1> rp;\n"
      << "  // a stage without ripple: the table is flat\n"
      << "  if (!ptp::is_ok(rp.set_params(kRipple)) || "
         "std::fabs(rp.accel_gain_at(ptp::Position::from_counts(5000))) > 1e-3f) return "
         "3;\n"
      << "  if (!ptp::is_ok(fir.set_params(kFirInc)) || !ptp::is_ok(tail.set_params(kTail)) ||\n"
      << "      !ptp::is_ok(fr.set_params(kFriction)) || !kFfFriction) return 1;\n"
      << "  return std::fabs(kFriction.gain - 23.0) < 1e-3 ? 0 : 2; }\n";
  const std::string cc = std::string(PTP_CXX) + " -std=c++20 -Wall -Wextra -Wconversion -Werror -I" +
                         PTP_INCLUDE + " " + main_cpp.string() + " -o " + exe.string();
  ASSERT_EQ(std::system(cc.c_str()), 0);
  EXPECT_EQ(std::system(exe.string().c_str()), 0);
}

// ptp_tune ilc --move: the header names the cycle it was designed for; the old sample-count
// --pre-roll is refused (never silently ignored) and writes nothing.
TEST(TuneCli, TheIlcHeaderNamesItsCycle) {
  const fs::path frf_csv = tmp("cli_frf.csv"), out = tmp("cli_ilc.hpp");
  {
    const paper1::Setup s;
    std::ofstream o(frf_csv);
    o.precision(17);
    o << "freq_hz,magnitude,phase_rad\n";
    for (const auto& g : paper1::stage_frf(s.plant))
      o << g.freq_hz << "," << g.magnitude << "," << g.phase_rad << "\n";
  }
  const std::string base = std::string(PTP_TUNE_EXE) + " ilc --in " + frf_csv.string() + " --out " +
                           out.string() + " --kp 3.2768 --move 4000 --move-s 0.015";
  const auto header = [&](const std::string& extra) {
    fs::remove(out);
    if (std::system((base + extra + " > /dev/null 2>&1").c_str()) != 0) return std::string("(failed)");
    std::ifstream h(out);
    return std::string((std::istreambuf_iterator<char>(h)), {});
  };
  EXPECT_NE(header("").find("kIlcCycleSamples = 135;"), std::string::npos);  // 20 + 15 + 100 ms
  EXPECT_NE(header(" --cycle-s 0.16").find("kIlcCycleSamples = 160;"), std::string::npos);
  EXPECT_NE(header(" --pre-roll-s 0.04").find("kIlcCycleSamples = 155;"), std::string::npos);
  EXPECT_EQ(header(" --pre-roll 20"), "(failed)");
  EXPECT_FALSE(fs::exists(out));
}

// --machine: the machine description's loop rate must agree with the log's sample period; a
// contradiction names both and writes nothing.
TEST(TuneCli, AMachineThatContradictsTheLogIsRefused) {
  const fs::path in = write_step_record(), out = tmp("nct_machine.hpp"), cfg = tmp("machine.cfg"),
                 err = tmp("machine.err");
  fs::remove(out);
  std::ofstream(cfg) << "# my machine\nloop.rate_hz = 10000\n";
  const std::string cmd = std::string(PTP_TUNE_EXE) + " nct --in " + in.string() + " --out " + out.string() +
                          " --machine " + cfg.string() + " > /dev/null 2> " + err.string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_FALSE(fs::exists(out));
  std::ifstream e(err);
  const std::string text((std::istreambuf_iterator<char>(e)), {});
  EXPECT_NE(text.find("contradicts loop.rate_hz = 10000"), std::string::npos) << text;
  EXPECT_NE(text.find("machine.cfg:2"), std::string::npos) << text;
  std::ofstream(cfg) << "loop.rate_hz = 5000\n";
  EXPECT_EQ(std::system((std::string(PTP_TUNE_EXE) + " nct --in " + in.string() + " --out " + out.string() +
                         " --machine " + cfg.string() + " > /dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_TRUE(fs::exists(out));
}

// ptp_tune decode: a captured stream of log frames (one byte lost in transit) -> the CSV the
// other subcommands read, the damaged record left out and reported.
TEST(TuneCli, DecodesALogStream) {
  std::vector<std::uint8_t> bytes;
  std::array<std::uint8_t, ptp::log::max_frame_size(64)> buf{};
  std::uint16_t seq = 0;
  auto add = [&](std::size_t n) {
    bytes.insert(bytes.end(), buf.begin(), buf.begin() + static_cast<long>(n));
  };
  add(ptp::log::encode_header(seq++, 1, "t_s,current_A,position_um", buf.data(), buf.size()));
  std::size_t damaged_at = 0;
  for (int k = 0; k < 50; ++k) {
    if (k == 20) damaged_at = bytes.size() + 4;
    add(ptp::log::encode_record<3>(seq++, 1, {static_cast<float>(k) * 0.5f, 2.0f, static_cast<float>(k * k)},
                                   buf.data(), buf.size()));
  }
  bytes.erase(bytes.begin() + static_cast<long>(damaged_at));
  const fs::path in = tmp("uart.bin"), out = tmp("log.csv"), err = tmp("decode.err");
  std::ofstream(in, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  const std::string cmd = std::string(PTP_TUNE_EXE) + " decode --in " + in.string() + " --out " +
                          out.string() + " > /dev/null 2> " + err.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  tune::Table t;
  std::string e;
  ASSERT_TRUE(tune::read_csv(out.string(), {"t_s", "current_A", "position_um"}, t, e)) << e;
  ASSERT_EQ(t.rows(), 49u);
  EXPECT_EQ(t.col("t_s")[19], 9.5);
  EXPECT_EQ(t.col("t_s")[20], 10.5);  // record 20 was damaged: 21 follows
  EXPECT_EQ(t.col("position_um")[48], 49.0 * 49.0);
  std::ifstream log(err);
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  EXPECT_NE(text.find("1 damaged, 1 missing, 49 rows"), std::string::npos) << text;
}

// An excitation record of paper 1's stage (its linear part, the encoder and the random force) in
// the columns ptp_tune frf reads.
fs::path write_stage_record(const std::string& name, double seconds) {
  ptp::sim::LinearStageParams stage;
  stage.substeps = 200;
  stage.friction = {};
  stage.friction.model = ptp::sim::FrictionModel::none;
  stage.disturbance.cogging_amplitude = stage.disturbance.ripple = 0.0;
  const auto rec =
      host::stage_experiment(stage, 150.0, {.amplitude = 0.02, .prbs_order = 17, .repeats = 0}, seconds);
  const fs::path p = tmp(name);
  std::ofstream o(p);
  o.precision(10);
  o << "t_s,excitation,command,position\n";
  for (std::size_t k = 0; k < rec.excitation.size(); ++k)
    o << static_cast<double>(k) * 1e-3 << "," << rec.excitation[k] << "," << rec.command[k] << ","
      << rec.position[k] << "\n";
  return p;
}

// frf on the record: the table ptp_tune ilc reads, each trusted point within 1 dB and 5 degrees of
// the sampled model, a report and its plot; then ilc designs from it, leaving out the points the
// estimate does not trust.
TEST(TuneFrf, MeasuresTheStageAndIlcDesignsFromIt) {
  const fs::path in = write_stage_record("stage.csv", 60.0), out = tmp("frf.csv"), rep = tmp("frf.md");
  const std::string cmd = std::string(PTP_TUNE_EXE) + " frf --in " + in.string() + " --out " + out.string() +
                          " --report " + rep.string() +
                          " --period 0.001 --f-min 1 --f-max 500 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto t =
      read_ok(out, {"freq_hz", "magnitude", "phase_rad", "coherence", "magnitude_error", "trusted"});
  ASSERT_GT(t.rows(), 40u);
  ptp::sim::LinearStageParams stage;
  stage.substeps = 200;
  std::size_t trusted = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    EXPECT_EQ(t.col("trusted")[i] > 0.5, t.col("coherence")[i] >= 0.9);
    if (t.col("trusted")[i] < 0.5) continue;
    ++trusted;
    const auto m = ptp::sim::linear_stage_frf_sampled(stage, t.col("freq_hz")[i]);
    EXPECT_NEAR(20.0 * std::log10(t.col("magnitude")[i] / m.magnitude), 0.0, 1.0) << t.col("freq_hz")[i];
    EXPECT_NEAR(
        std::remainder(t.col("phase_rad")[i] - m.phase_rad, 2.0 * 3.141592653589793) * 57.29577951308232, 0.0,
        5.0)
        << t.col("freq_hz")[i];
  }
  EXPECT_GT(trusted, t.rows() - 3);
  std::ifstream r(rep);
  const std::string report((std::istreambuf_iterator<char>(r)), {});
  EXPECT_NE(report.find("Closed loop: G = S(excitation,position) / S(excitation,command)"),
            std::string::npos);
  EXPECT_NE(report.find(std::to_string(trusted) + " of " + std::to_string(t.rows()) + " points trusted"),
            std::string::npos)
      << report;
  EXPECT_TRUE(fs::exists(rep.string() + ".csv"));
  // the design steps read it: ilc with the P gain of the experiment (m per m/s: Kp in 1/s)
  const fs::path hdr = tmp("ilc.hpp"), irep = tmp("ilc.md");
  ASSERT_EQ(std::system((std::string(PTP_TUNE_EXE) + " ilc --in " + out.string() + " --out " + hdr.string() +
                         " --report " + irep.string() + " --kp 150 > /dev/null 2>&1")
                            .c_str()),
            0);
  std::ifstream ir(irep);
  const std::string ireport((std::istreambuf_iterator<char>(ir)), {});
  if (trusted < t.rows()) {
    EXPECT_NE(ireport.find(std::to_string(t.rows() - trusted) + " of " + std::to_string(t.rows()) +
                           " FRF points left out (coherence below 0.9)"),
              std::string::npos)
        << ireport;
  }
}

// Issue 35's silent cases, one row each: the malformed input, the exit code it must get (2: bad
// input, 3: a result no block would accept, never written), and the words of its message. All but
// two rows (the 1e300 gains and the table number, refused before too) exited 0 before, ran into
// UB (--from 1e30) or wrote a file.
struct BadRun {
  std::string name;     // the case
  std::string args;     // after "ptp_tune"; IN, OUT and DIR are replaced by paths
  int rc;               // the exit status it must get
  std::string message;  // a part of its stderr
};
TEST(TuneCli, EveryMalformedInputFailsNamingItAndWritesNothing) {
  const fs::path dir = tmp("x").parent_path();
  const auto put = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const paper1::Setup s;
  const auto frf = [&](double f_lo, double f_hi, int n, double mag_sign) {
    std::string text = "freq_hz,magnitude,phase_rad\n";
    for (int i = 0; i < n; ++i) {
      const double f = f_lo + (f_hi - f_lo) * i / std::max(1, n - 1);
      const auto g = ptp::sim::linear_stage_frf(s.plant, f);
      text += std::to_string(f) + "," + std::to_string(mag_sign * g.magnitude * paper1::kU / paper1::kCount) +
              "," + std::to_string(g.phase_rad) + "\n";
    }
    return text;
  };
  put("frf3.csv", frf(0.5, 1.5, 3, 1.0));
  put("frf_neg.csv", frf(1.0, 400.0, 50, -1.0));
  put("frf_nyq.csv", frf(1.0, 900.0, 50, 1.0));  // 900 Hz beyond 500 Hz at 1 kHz
  put("frf_ok.csv", frf(1.0, 400.0, 50, 1.0));
  // paper 1's stage with its velocity filter's corner halved (the P loop unstable at Kp 200), and
  // with twice the mass (eq. 4's best design predicted to miss the targets)
  const auto stage_table = [&](const char* name, double mass, double lowpass) {
    paper1::Setup v;
    v.plant.mass *= mass;
    v.plant.lowpass_hz *= lowpass;
    std::ostringstream o;
    o.precision(17);
    o << "freq_hz,magnitude,phase_rad\n";
    for (const auto& g : paper1::stage_frf(v.plant))
      o << g.freq_hz << "," << g.magnitude << "," << g.phase_rad << "\n";
    put(name, o.str());
  };
  stage_table("frf_lowpass_half.csv", 1.0, 0.5);
  stage_table("frf_mass2.csv", 2.0, 1.0);
  put("sweep_all_osc.csv", "kp,current_pp_A\n0.1,9\n0.2,9\n0.4,9\n");
  put("sweep_huge.csv", "kp,current_pp_A\n1e299,0.1\n1e300,9\n");
  {
    std::string cycle = "xr,vhat\n";
    for (int k = 0; k < 200; ++k)
      cycle += std::to_string(k < 50 ? 0.0 : (k < 150 ? (k - 50) * 40.0 : 4000.0)) + "," +
               (k % 7 == 3 ? "1e300" : "-1e300") + "\n";
    put("cycle_huge.csv", cycle);
  }
  // log streams: a header naming a column twice, and a record holding NaN
  const auto stream = [&](const std::string& name, const char* columns, float v) {
    std::vector<std::uint8_t> bytes;
    std::array<std::uint8_t, ptp::log::max_frame_size(64)> buf{};
    std::uint16_t seq = 0;
    const auto add = [&](std::size_t n) {
      bytes.insert(bytes.end(), buf.begin(), buf.begin() + static_cast<long>(n));
    };
    add(ptp::log::encode_header(seq++, 1, columns, buf.data(), buf.size()));
    for (int k = 0; k < 5; ++k)
      add(ptp::log::encode_record<2>(seq++, 1, {1.0f, k == 2 ? v : 2.0f}, buf.data(), buf.size()));
    std::ofstream(dir / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return (dir / name).string();
  };
  {  // two tables, table 1's header damaged in transit: table 2 keeps its number
    std::vector<std::uint8_t> bytes;
    std::array<std::uint8_t, ptp::log::max_frame_size(64)> buf{};
    std::uint16_t seq = 0;
    const auto add = [&](std::size_t n) {
      bytes.insert(bytes.end(), buf.begin(), buf.begin() + static_cast<long>(n));
    };
    add(ptp::log::encode_header(seq++, 1, "a,b", buf.data(), buf.size()));
    for (int k = 0; k < 5; ++k)
      add(ptp::log::encode_record<2>(seq++, 1, {1.0f, 2.0f}, buf.data(), buf.size()));
    add(ptp::log::encode_header(seq++, 2, "kp,pp", buf.data(), buf.size()));
    for (int k = 0; k < 3; ++k)
      add(ptp::log::encode_record<2>(seq++, 2, {0.5f, 0.1f}, buf.data(), buf.size()));
    bytes.erase(bytes.begin() + 3);
    std::ofstream(dir / "lost1.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  stream("dup.bin", "a,a", 2.0f);
  stream("nan.bin", "a,b", std::numeric_limits<float>::quiet_NaN());
  stream("ok.bin", "a,b", 2.0f);
  const fs::path step = write_step_record();
  {  // the step record with its time in ms, and with its positions in mm
    std::ifstream f(step);
    std::string line, ms = "", mm = "";
    std::getline(f, line);
    ms = mm = line + "\n";
    while (std::getline(f, line)) {
      double t = 0, i = 0, x = 0, m = 0;
      if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &i, &x, &m) != 4) continue;
      char b[200];
      std::snprintf(b, sizeof b, "%.6f,%.1f,%.6f,%.6f\n", t * 1e3, i, x, m);
      ms += b;
      std::snprintf(b, sizeof b, "%.6f,%.1f,%.9f,%.9f\n", t, i, x * 1e-3, m * 1e-3);
      mm += b;
    }
    put("step_ms.csv", ms);
    put("step_mm.csv", mm);
  }
  {  // excitation records: one too short for 4 segments, one whose 'excitation' is not what moved it
    std::string shortrec = "excitation,command,position\n", unrelated = shortrec;
    ptp::sim::Random rnd(5);
    for (int k = 0; k < 20000; ++k) {
      const double a = rnd.gaussian(), b = rnd.gaussian();
      if (k < 6000) shortrec += std::to_string(a) + "," + std::to_string(a) + "," + std::to_string(b) + "\n";
      unrelated += std::to_string(a) + "," + std::to_string(b) + "," + std::to_string(b) + "\n";
    }
    put("frf_short.csv", shortrec);
    put("frf_unrelated.csv", unrelated);
  }
  {  // a measured FRF whose 20-100 Hz points did not reach the coherence threshold
    std::string text = "freq_hz,magnitude,phase_rad,coherence\n";
    for (double f = 1.0; f < 450.0; f *= 1.12) {
      const auto g = ptp::sim::linear_stage_frf(s.plant, f);
      text += std::to_string(f) + "," + std::to_string(g.magnitude * paper1::kU / paper1::kCount) + "," +
              std::to_string(g.phase_rad) + "," + (f > 20.0 && f < 100.0 ? "0.5" : "0.99") + "\n";
    }
    put("frf_hole.csv", text);
  }
  put("twice.machine", "loop.rate_hz = 5000\nloop.rate_hz = 1000\n");
  put("twice5k.machine", "loop.rate_hz = 5000\n");
  put("neg.machine", "loop.rate_hz = 5000\nplant.current_limit = -6\n");
  put("typo.machine", "loop.rate_hz = 5000\nplant.tabel_mass = 20\n");
  put("prefix.machine", "loop.rate_hz = 5000\nplnat.mass = 20\n");
  put("axis.machine", "loop.rate_hz = 5000\nplant.x.mass = 20\n");  // a paper-1 key has no axes
  put("both.machine", "loop.rate_hz = 5000\nplant.mass = 7.9\nplant.y.table_mass = 5.4\ndesign.zeta = 2\n");

  const std::vector<BadRun> runs = {
      {"a mistyped option", "nct --in STEP --out OUT --chrod 50", 2, "unknown option --chrod"},
      {"an option given twice", "nct --in STEP --out OUT --chord 50 --chord 60", 2, "--chord given twice"},
      {"a window start beyond any count (was UB)", "fir --in DIR/cycle_huge.csv --out OUT --from 1e30", 2,
       "--from 1e30: must be a whole number"},
      {"a fractional tap count", "fir --in DIR/cycle_huge.csv --out OUT --n1 2.5", 2, "--n1 2.5"},
      {"a learned signal near 1e300", "fir --in DIR/cycle_huge.csv --out OUT", 3, "nothing written"},
      {"ff: a learned signal near 1e300", "ff --in DIR/cycle_huge.csv --out OUT", 3, "nothing written"},
      {"ff: a negative tail corner", "ff --in DIR/cycle_huge.csv --out OUT --tail-corner -1", 2,
       "--tail-corner must be >= 0"},
      {"ff: a fractional tap count", "ff --in DIR/cycle_huge.csv --out OUT --n2 2.5", 2, "--n2 2.5"},
      {"ff: a file without its columns", "ff --in DIR/frf_ok.csv --out OUT", 2, "missing column 'xr'"},
      {"every gain of the sweep oscillates",
       "pi --in DIR/sweep_all_osc.csv --out OUT --K 1 --alpha 50 --us 6", 2,
       "oscillates at every gain tried"},
      {"gains near 1e300", "pi --in DIR/sweep_huge.csv --out OUT --K 1 --alpha 50 --us 6", 2,
       "gains: inconsistent"},
      {"a 3-point FRF at 0.5-1.5 Hz", "ilc --in DIR/frf3.csv --out OUT --kp 1", 2, "at least 8 points"},
      {"negative magnitudes", "ilc --in DIR/frf_neg.csv --out OUT --kp 1", 2, "magnitude > 0"},
      {"frequencies beyond Nyquist", "ilc --in DIR/frf_nyq.csv --out OUT --kp 1", 2, "Nyquist"},
      {"an unstable P loop (lowpass halved, Kp 200 1/s)",
       "ilc --in DIR/frf_lowpass_half.csv --out OUT --kp 3.2768 --move 4000 --move-s 0.015", 2,
       "the P loop is unstable with this Kp on the FRF: gain margin 0.75"},
      {"a design predicted to miss the targets (mass x2, eq. 4 only)",
       "ilc --in DIR/frf_mass2.csv --out OUT --kp 3.2768 --move 4000 --move-s 0.015", 3,
       "is predicted to miss the targets"},
      {"a sample period of 0", "ilc --in DIR/frf_ok.csv --out OUT --kp 1 --period 0", 2, "--period 0"},
      {"ilc: a learning band over untrusted FRF points", "ilc --in DIR/frf_hole.csv --out OUT --kp 3.2768", 3,
       "needs the FRF between"},
      {"frf: no sample period", "frf --in DIR/frf_short.csv --out OUT", 2, "--period is required"},
      {"frf: a log too short for its segments", "frf --in DIR/frf_short.csv --out OUT --period 0.001", 2,
       "give fewer than 4 segments of 4096"},
      {"frf: an excitation the response does not follow",
       "frf --in DIR/frf_unrelated.csv --out OUT --period 0.001 --segment 1024", 3,
       "no point reaches coherence"},
      {"frf: an unknown window", "frf --in DIR/frf_unrelated.csv --out OUT --period 0.001 --window flat", 2,
       "--window flat"},
      {"frf: a column the log does not have",
       "frf --in DIR/frf_unrelated.csv --out OUT --period 0.001 --output pos", 2, "missing column 'pos'"},
      {"frf: a period that contradicts the machine",
       "frf --in DIR/frf_unrelated.csv --out OUT --period 0.001 --machine DIR/twice5k.machine", 2,
       "contradicts loop.rate_hz = 5000"},
      {"a table number beyond the stream", "decode --in DIR/ok.bin --out OUT --table 1e30", 2,
       "--table 1e30"},
      {"an output in a missing directory", "decode --in DIR/ok.bin --out DIR/missing/x.csv", 2,
       "cannot write"},
      {"a table whose header frame was lost", "decode --in DIR/lost1.bin --out OUT", 2,
       "table 1: its header frame was lost, so its 5 rows have no column names"},
      {"a table number the stream does not hold", "decode --in DIR/lost1.bin --out OUT --table 3", 2,
       "--table 3: no such table in the stream (it holds 1, 2)"},
      {"a column named twice", "decode --in DIR/dup.bin --out OUT", 2, "names column 'a' twice"},
      {"a NaN in the log", "decode --in DIR/nan.bin --out OUT", 2, "column 'b' is nan"},
      {"a report in a missing directory", "nct --in STEP --out OUT --report DIR/missing/r.md", 2,
       "cannot write"},
      {"time in ms, not s", "nct --in DIR/step_ms.csv --out OUT", 2, "is t_s in seconds?"},
      {"positions in mm, not um", "nct --in DIR/step_mm.csv --out OUT", 2, "is position_um in um?"},
      {"a machine file with a key twice", "nct --in STEP --out OUT --machine DIR/twice.machine", 2,
       "given twice"},
      {"a machine file with a mistyped plant key", "nct --in STEP --out OUT --machine DIR/typo.machine", 2,
       "unknown key plant.tabel_mass is not a plant key"},
      {"a machine file with a mistyped prefix", "nct --in STEP --out OUT --machine DIR/prefix.machine", 2,
       "unknown key plnat.mass"},
      {"a machine file with a per-axis paper-1 key", "nct --in STEP --out OUT --machine DIR/axis.machine", 2,
       "unknown key plant.x.mass"},
      {"a negative current limit",
       "pi --in DIR/sweep_all_osc.csv --out OUT --K 1 --alpha 50 --machine DIR/neg.machine", 2,
       "plant.current_limit must be > 0 A"},
  };
  const auto replace = [](std::string text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
    return text;
  };
  for (const BadRun& r : runs) {
    const fs::path out = dir / "out.hpp", err = dir / "err.txt";
    fs::remove(out);
    std::string args =
        replace(replace(replace(r.args, "OUT", out.string()), "STEP", step.string()), "DIR", dir.string());
    const int status =
        std::system((std::string(PTP_TUNE_EXE) + " " + args + " > /dev/null 2> " + err.string()).c_str());
    ASSERT_TRUE(WIFEXITED(status)) << r.name;
    std::ifstream e(err);
    const std::string text((std::istreambuf_iterator<char>(e)), {});
    EXPECT_EQ(WEXITSTATUS(status), r.rc) << r.name << ": " << text;
    EXPECT_NE(text.find(r.message), std::string::npos) << r.name << ": " << text;
    EXPECT_FALSE(fs::exists(out)) << r.name << ": a file was written";
  }
  // what must pass: table 2 of the damaged stream by its number; a machine file of both papers' keys
  const fs::path csv = dir / "t2.csv", err = dir / "err.txt";
  ASSERT_EQ(std::system((std::string(PTP_TUNE_EXE) + " decode --in " + (dir / "lost1.bin").string() +
                         " --out " + csv.string() + " --table 2 > /dev/null 2> " + err.string())
                            .c_str()),
            0);
  tune::Table t2;
  std::string e2;
  ASSERT_TRUE(tune::read_csv(csv.string(), {"kp", "pp"}, t2, e2)) << e2;
  EXPECT_EQ(t2.rows(), 3u);
  (void)std::system((std::string(PTP_TUNE_EXE) + " nct --in " + step.string() + " --out " +
                     (dir / "n.hpp").string() + " --machine " + (dir / "both.machine").string() +
                     " > /dev/null 2> " + err.string())
                        .c_str());
  std::ifstream ef(err);
  const std::string etext((std::istreambuf_iterator<char>(ef)), {});
  EXPECT_EQ(etext.find("unknown key"), std::string::npos) << etext;
  // the well-formed inputs of the same kind pass (the checks refuse only what they name)
  const fs::path out = dir / "good.hpp";
  EXPECT_EQ(std::system((std::string(PTP_TUNE_EXE) + " decode --in " + (dir / "ok.bin").string() + " --out " +
                         out.string() + " > /dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_EQ(
      std::system((std::string(PTP_TUNE_EXE) + " ilc --in " + (dir / "frf_ok.csv").string() + " --out " +
                   out.string() + " --kp " + std::to_string(s.kp_units()) + " > /dev/null 2>&1")
                      .c_str()),
      0);
}

}  // namespace
