// SPDX-License-Identifier: MIT
// ptp_paper1 — reproduces Wu, Xiong, Lee, Ding on the simulated linear-motor stage:
// P only, P + look-ahead ILC (Fig. 5), the FIR fitted to the ILC for n2 = 0..6 (Fig. 6,
// Table 2), P + FIR + SMC on the base move and the robustness cases 1, 2, 3a, 3b, 4, and
// the same loops in float and fixed point. Prints paper-vs-ours tables.
//
//   ptp_paper1 [--config FILE] [--set key=value]... [--csv DIR] [--json FILE] [--quick] [--sweep]
////
// The experiments are computed in experiments.hpp, the procedure of --sweep and of the verdict in
// procedure.hpp, the keys read in settings.hpp, the files written in outputs.hpp: this file prints.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../common/field_table.hpp"
#include "../common/host_io.hpp"
#include "experiments.hpp"
#include "outputs.hpp"
#include "procedure.hpp"
#include "settings.hpp"

using namespace paper1;

namespace {

struct PaperRef {
  double over, settle, maxe;  // NaN where the paper gives no figure
};

void print_row(const char* name, const PaperRef& p, const Metrics& m) {
  const auto f = [](double v) {
    static char b[4][16];
    static int i = 0;
    i = (i + 1) % 4;
    if (std::isnan(v))
      std::snprintf(b[i], 16, "%8s", "-");
    else
      std::snprintf(b[i], 16, "%8.1f", v);
    return b[i];
  };
  std::printf("  %-34s %s %s %s | %8.1f %8.1f %8.1f\n", name, f(p.over), f(p.settle), f(p.maxe),
              m.overshoot_um, m.settle_ms, m.max_err_um);
}
void print_header(const char* title) {
  std::printf("\n%s\n  %-34s %8s %8s %8s | %8s %8s %8s\n", title, "", "paper", "", "", "ours", "", "");
  std::printf("  %-34s %8s %8s %8s | %8s %8s %8s\n", "", "over um", "t_s ms", "max um", "over um", "t_s ms",
              "max um");
}

int usage(int rc) {
  std::printf(
      "usage: ptp_paper1 [--config FILE] [--set key=value]... [--csv DIR] [--json FILE] [--quick] [--sweep]\n"
      "                  [--offsets] [--keys]\n"
      "  --config FILE   key = value lines (see docs/paper1.md, 'Parameters')\n"
      "  --set k=v       one parameter (after --config; may repeat)\n"
      "  --csv DIR       write CSV traces into DIR (plots: tools/plot_paper1.py DIR)\n"
      "  --json FILE     write the JSON summary\n"
      "  --quick         one noise seed instead of five (faster, less strict)\n"
      "  --sweep         the design procedure on variants of the stage (mass, friction): one robustness\n"
      "                  table (and sweep1.csv + a plot with --csv)\n"
      "  --offsets       P + ILC at places of the travel (0 .. +-1 m, the int32 wrap of the count), each\n"
      "                  scalar: the same figures as at the origin (docs/blocks.md, 'Positions')\n"
      "  --keys          the demo's own keys: unit, valid range, default, meaning (Markdown)\n");
  return rc;
}

/// ILC design from the stage FRF (eqs. 9-12): the bands and the exact per-cycle factor.
void print_ilc_design(const Setup& s, const IlcDesign& d) {
  const auto& chosen = d.chosen;
  const double kp = d.kp;
  std::printf(
      "\nILC design on the stage FRF (eqs. 9-12): Kp|G| = 1 at %.1f Hz, so eq. 10 (Kp|G| >> 1) is not the "
      "limit\n",
      d.f_unity);
  std::printf("  %-12s %6s %6s | %10s %10s | %12s %12s | %s\n", "", "k/Kp", "tau ms", "eq.10 band",
              "eq.9 band", "|G^| @1 Hz", "eq.11 k/Kp", "worst |F| with the band");
  for (const auto& r : d.rows)
    std::printf(
        "  %-12s %6.2f %6.1f | %7.1f Hz %7.1f Hz | %12.3f %12.2f | %.3f at %.1f Hz (%.0f Hz band, %zu "
        "sect.)\n",
        r.name, r.k / kp, r.tau_s * 1e3, r.band10, r.band9, r.factor_1hz, r.k11_ratio, r.worst, r.f_worst,
        r.fc, r.sections);
  if (chosen.status == ptp::Status::inconsistent)
    std::printf(
        "  from the FRF: no design (choose_ilc: inconsistent): the P loop itself is unstable with Kp %.0f "
        "1/s on "
        "this\n  FRF (gain margin %.2f at %.1f Hz, Kp G crossing the negative real axis): lower ctrl.kp\n",
        s.kp, chosen.gain_margin, chosen.gain_margin_hz);
  else
    std::printf(
        "  from the FRF: choose_ilc (%s, %zu candidates with |F| <= 1.0025): the P-only error of the move "
        "predicted "
        "%.0f um,\n  after 10 cycles %.1f um during the move and %.1f um from 3 ms after it (linear model, "
        "no "
        "friction)\n",
        ptp::to_string(chosen.status), chosen.candidates, chosen.p_only_max * kCount * 1e6,
        chosen.move_max * kCount * 1e6, chosen.settle_max * kCount * 1e6);
  std::printf(
      "  |G^| @1 Hz: error left per cycle at low frequency (eq. 8a); eq. 11 k at 1 Hz; |F| = |1 - Q(1 - "
      "G^)| over\n"
      "  0.5-%.0f Hz with the zero-phase band Q (< 1 converges, 1 stalls where Q = 0). No band that keeps "
      "|F| <= 1\n"
      "  everywhere can learn the ~73 Hz closed-loop mode (they stall at 7-50 um); ours exceeds 1 there in "
      "the\n"
      "  linear model. On the nominal stage 300 cycles (friction, 0.5 um counts) show no growth\n"
      "  (tests/test_paper1_scenario.cpp); this run's own cycles are judged below. The divergence guard\n"
      "  (IlcParams::divergence_cycles) is the safety net on a machine.\n",
      0.5 / s.period_s());
}

/// P only (cycle 1) against the paper, then P + ILC per cycle with our gains and the paper's.
void print_p_only_and_ilc(const Setup& s, const IlcTables& il) {
  const auto& ours = il.ours;
  const auto& paper_ilc = il.paper_ilc;
  const Metrics& m1 = ours.cycles.front();
  std::printf("\nP only (cycle 1)                 paper    ours\n");
  std::printf("  lag at half stroke [ms]       %6.1f  %6.2f\n", 4.5, ours.lag_ms);
  std::printf("  max tracking error [um]       %6.0f  %6.1f\n", 1000.0, m1.max_err_um);
  std::printf("  overshoot [um]                %6.0f  %6.1f\n", 65.0, m1.overshoot_um);
  std::printf("  ringing period [ms]           %6.0f  %6.1f\n", 14.0, il.ring);
  std::printf("  5 um-stabilised time [ms]     %6.0f  %6.1f\n", 65.0, m1.settle_ms);
  std::printf("  steady-state error [um]       %6.0f  %6.1f\n", 5.0, m1.steady_um);

  std::printf(
      "\nP + ILC per cycle (ours: k/Kp %.2f, tau %g ms, %.0f Hz zero-phase band; paper gains: k/Kp 0.25, "
      "tau 4 ms, 50 Hz)\n",
      s.ilc_k_ratio, static_cast<double>(s.ilc.tau_samples) * s.period_s() * 1e3, s.ilc.cutoff_hz);
  std::printf("  cycle |        ours: over um  t_s ms  max um | paper gains: over um  t_s ms  max um\n");
  for (std::size_t c = 0; c < ours.cycles.size(); ++c) {
    const auto n = c + 1;
    if (!(n <= 10 || n == 15 || n == 20 || n == 30 || n == 40)) continue;
    const auto& a = ours.cycles[c];
    const auto& b = paper_ilc.cycles[std::min(c, paper_ilc.cycles.size() - 1)];
    std::printf("  %5zu | %20.1f %7.1f %7.1f | %20.1f %7.1f %7.1f\n", n, a.overshoot_um, a.settle_ms,
                a.max_err_um, b.overshoot_um, b.settle_ms, b.max_err_um);
  }
  std::printf(
      "  targets (over <= 8 um, t_s <= 3 ms, max <= 20 um) first met at cycle: ours %d, paper gains %d"
      " (paper, on hardware: 30 for over/t_s, 15 for max error)\n",
      first_meeting(ours.cycles), first_meeting(paper_ilc.cycles));
  std::printf(
      "  growth (ours, %zu cycles): %s: cycle %zu %.1f um max error, the lowest %.1f um at cycle %zu%s\n",
      ours.cycles.size(), il.grows ? "GROWS" : "none", ours.cycles.size(), ours.cycles.back().max_err_um,
      ours.cycles[il.best].max_err_um, il.best + 1,
      il.grows ? " (learning diverges on this stage: lower k)" : "");
  if (ours.frozen_at > 0)
    std::printf(
        "  divergence guard (ilc.divergence_cycles %u, peak error 4x above the least): TRIPPED at cycle %d:"
        " learning frozen, v^ kept (the cycles after it run on the frozen v^)\n",
        static_cast<unsigned>(s.ilc.divergence_cycles), ours.frozen_at);
  else
    std::printf("  divergence guard (ilc.divergence_cycles %u): %s\n",
                static_cast<unsigned>(s.ilc.divergence_cycles),
                s.ilc.divergence_cycles > 0 ? "not tripped" : "off");
  if (!ptp::is_usable(il.warm_design)) {
    std::printf("  warm start: none (choose_ilc on the stage's FRF: %s)\n", ptp::to_string(il.warm_design));
    return;
  }
  std::printf(
      "  warm start (the FRF's design, v^ preloaded with what %u cycles learn on the stage's FRF, "
      "design::ilc_model_learned):\n  cycle 1 %.1f um over, %.0f ms, %.1f um max; targets first met at "
      "cycle %d (from v^ = 0: %d)\n",
      il.warm_cycles, il.warm_cycle1.overshoot_um, il.warm_cycle1.settle_ms, il.warm_cycle1.max_err_um,
      il.warm_first, il.cold_first);
}

/// Table 2: SSD of the FIR fits for n2 = 0..6 (paper structure, n1 = 3) against the paper's.
void print_table2(const Table2& t) {
  std::printf(
      "\nTable 2: SSD between the ILC signal and the FIR (n1 = 3), 1e5 U^2, over the Remark 7 window (%zu "
      "samples)\n",
      t.kl - t.k1 + 1);
  std::printf("  n2            ");
  for (int i = 0; i < 7; ++i) std::printf("%8d", i);
  std::printf("\n  paper         ");
  for (double v : kPaperSsd) std::printf("%8.1f", v);
  std::printf("\n  ours (eq. 15) ");
  for (double v : t.ssd_fit) std::printf("%8.1f", v);
  std::printf("\n  ours + eq. 16 ");
  for (double v : t.ssd_eq16) std::printf("%8.1f", v);
  std::printf("\n  held out      ");
  for (double v : t.ssd_held_out) std::printf("%8.1f", v);
  std::printf(
      "\n  held out: the eq. 16 fit to the base move scored on the learned signal of a %.0f mm / %.0f ms "
      "move "
      "(not\n  a case; its Remark 7 window, %zu samples): least at n2 = %d\n",
      kHeldOutDistance * 1e3, kHeldOutDuration * 1e3, t.held_window, t.n2_held_out);
}

/// One line on the ripple table: where it was learned, what the fit found, or why there is none.
void print_ripple(const Setup& s, const RippleResult& r) {
  if (r.status == ptp::Status::not_ready && !(s.ripple_pitch_m > 0.0)) {
    std::printf("  ripple feedforward: none (ripple.pitch_mm = 0)\n");
    return;
  }
  if (ptp::is_error(r.status)) {
    std::printf("  ripple feedforward: fit %s, our loop runs without it\n", ptp::to_string(r.status));
    return;
  }
  std::printf(
      "  ripple feedforward: the base move learned at %d places over the %.0f mm pitch, the FIR's prediction "
      "subtracted -> %s; g_a %.3f +- %.3f, g_v +- %.4f U per count\n",
      s.ripple_places, s.ripple_pitch_m * 1e3, ptp::to_string(r.status), r.accel_mean, r.accel_amplitude,
      r.rate_amplitude);
}

/// P + FIR + SMC trained once on the base move: the fits, then the base move and the paper's cases 1-4.
void print_fir_smc(const Setup& s, const FirCases& f) {
  std::printf(
      "\nFIR fits: paper structure n1 3, n2 4, eq. 16 -> %s, sum w^ = %.2e; ours on increments n1 10, n2 8 + "
      "one-pole tail at %.0f rad/s, ridge %.0e -> %s\n",
      ptp::to_string(f.fit_paper.status), f.paper_sum, s.tail_corner, s.fir_ridge,
      ptp::to_string(f.fit_ours.status));
  std::printf(
      "  ours, n1/n2: SSD on the fitted cycle / on the held-out %.0f mm / %.0f ms move's (1e5 U^2)\n   ",
      kHeldOutDistance * 1e3, kHeldOutDuration * 1e3);
  for (const auto& w : f.windows) std::printf("  %zu/%zu %.2f / %.2f", w.n1, w.n2, w.ssd, w.held_out);
  std::printf("\n");
  std::printf("  w^ (paper structure):");
  for (double c : f.fit_paper.coeffs) std::printf(" %.4f", c);
  std::printf("\n");
  print_ripple(s, f.ripple);
  if (s.has_friction_term())
    std::printf(
        "  friction feedforward: fitted with our FIR on the base move and a %.0f mm / %.0f ms move (learned "
        "40 "
        "cycles), sign full from %.1f mm/s -> gain %.1f U (the plant's F_c / kv: %.1f U)\n",
        s.friction_move_m * 1e3, s.friction_move_s * 1e3, s.friction_band_m_s * 1e3, f.fit_ours.coeffs.back(),
        s.plant.friction.coulomb / s.plant.kv / kU);
  else
    std::printf("  friction feedforward: none (friction.move_mm = 0)\n");

  print_header(
      "P + FIR + SMC, trained once on the base move (ours: and its friction term on a second move; worst "
      "over seeds and moves; t_s = 5 um-stabilised time)");
  print_row("base, paper structure (7 taps)", {12, 2, NAN}, f.base_paper.m);
  print_row("base, ours (18 taps + tail)", {12, 2, NAN}, f.base_ours.m);
  print_row("case 1: 8 mm / 25 ms (7.5 g)", {43.5, 5, NAN}, f.r1.m);
  print_row("case 1, no friction term", {43.5, 5, NAN}, f.r1_plain.m);
  print_row("case 1, paper structure", {43.5, 5, NAN}, f.p1.m);
  print_row("case 2: +2 mm then to -2 mm", {10.5, 1, NAN}, f.r2.m);
  print_row("case 3a: reciprocating 6 x 2 mm", {10.5, 3, NAN}, f.r3a.m);
  print_row("case 3b: stair 6 x 2 mm", {15, 8, NAN}, f.r3b.m);
  print_row("case 3b, no ripple table", {15, 8, NAN}, f.r3b_plain.m);
  print_row("case 3b, paper structure", {15, 8, NAN}, f.p3b.m);
  print_row("case 4: hammer (t_s = recovery)", {NAN, NAN, NAN}, f.r4.m);
  std::printf("  case 2 per move (paper: 4.5 um / ~0 ms forward, 10.5 um / 1 ms back):");
  for (std::size_t i = 0; i < f.c2.size(); ++i) {
    const auto m = segment_metrics(f.r2.trace, f.c2, i, 0.4);
    std::printf("  move %zu: %.1f um / %.0f ms", i + 1, m.overshoot_um, m.settle_ms);
  }
  std::printf("\n");
}

/// float and fixed point: the same loops as double.
void print_scalar_types(const ScalarRuns& r, const FirCases& f) {
  std::printf("\nScalar types (ILC cycle 10 | P + FIR + SMC base move): over um, t_s ms, max um\n");
  const auto pr = [](const char* n, const Metrics& a, const Metrics& b) {
    std::printf("  %-22s %7.1f %6.1f %7.1f | %7.1f %6.1f %7.1f\n", n, a.overshoot_um, a.settle_ms,
                a.max_err_um, b.overshoot_um, b.settle_ms, b.max_err_um);
  };
  pr("double", r.ilc_d.cycles.back(), f.base_ours.m);
  pr("float", r.ilc_f.cycles.back(), r.fir_f.m);
  pr("fixed Q15.16 (int32)", r.ilc_q.cycles.back(), r.fir_q.m);
}

/// The harder stages' table: the ILC alone, eq. 4's band against the learning filter (harder_one).
void print_harder(const Setup& s) {
  const std::vector<HarderVariant> variants = {
      {"nominal"}, {"mass x2", 2.0}, {"kv x0.5", 1, 0.5}, {"lowpass x0.5", 1, 1, 0.5}};
  std::printf(
      "\nHarder stages (the drive, not the load or friction): the ILC alone, designed from each stage's FRF\n"
      "  with eq. 4's zero-phase band and with a learning filter fitted to the FRF (up to %zu taps), "
      "learned\n"
      "  cold (v^ = 0) and warm-started (%u cycles on the FRF's model); the first cycle meeting 8 um / 3 ms "
      "/\n"
      "  20 um (-1: not in 12)\n",
      kLearningTaps, kSweepWarmCycles);
  std::printf("  %-13s | %-4s %4s | %-31s %4s %4s | %-24s %4s %4s | %s\n", "stage", "Kp", "GM",
              "eq. 4 (k/Kp, tau ms, band)", "cold", "warm", "filter (taps, alpha)", "cold", "warm",
              "by cycle 10");
  std::size_t met = 0;
  for (const auto& v : variants) {
    const HarderRow r = harder_one(s, v);
    met += r.met() ? 1u : 0u;
    char eq4[40], filter[32];
    std::snprintf(eq4, sizeof eq4, "%.2f, %.0f, %.0f Hz%s", r.eq4.k_ratio,
                  static_cast<double>(r.eq4.tau_samples) * s.period_s() * 1e3, r.eq4.cutoff_hz,
                  r.eq4.status == ptp::Status::warn_targets_missed ? " (misses)" : "");
    if (r.filter.taps > 1)
      std::snprintf(filter, sizeof filter, "%zu, %.2f", r.filter.taps, r.filter.alpha);
    else
      std::snprintf(filter, sizeof filter, "none (eq. 4 suffices)");
    std::printf("  %-13s | %3.0f%s %4.2f | %-31s %4d %4d | %-24s %4d %4d | %s\n", r.name.c_str(), r.kp,
                r.kp != s.kp ? "*" : " ", r.gain_margin, eq4, r.eq4_cold, r.eq4_warm, filter, r.filter_cold,
                r.filter_warm, r.met() ? "met" : "NOT met");
  }
  std::printf(
      "  GM: the P loop's gain margin on the FRF; Kp*: the P loop was unstable at the machine's Kp, lowered\n"
      "  to a 6 dB margin. By cycle 10: cold and warm-started, with the better design. %zu of %zu stages "
      "meet it\n",
      met, variants.size());
}

int run_sweep(const Setup& s, const std::string& csv_dir) {
  const std::vector<Variant> variants = {{"nominal"},
                                         {"mass x0.7", 0.7},
                                         {"mass x0.85", 0.85},
                                         {"mass x1.2", 1.2},
                                         {"mass x1.5", 1.5},
                                         {"friction x0.5", 1, 0.5},
                                         {"friction x0.7", 1, 0.7},
                                         {"friction x1.5", 1, 1.5},
                                         {"friction x2", 1, 2},
                                         {"loop 2 kHz", 1, 1, 2000.0}};
  const std::string frf = s.measured_frf_s > 0.0 ? "FRF measured on it (an excitation of " +
                                                       std::to_string(std::lround(s.measured_frf_s)) +
                                                       " s, design::estimate_frf)"
                                                 : std::string("FRF");
  std::printf(
      "ptp_paper1 --sweep: the ILC designed from each variant's %s (choose_ilc), warm-started from it, "
      "learned 40 "
      "cycles,\n  our FIR and friction term fitted to it, the ripple table fitted on the base move learned "
      "at %d places over the %.0f mm "
      "pitch, P + "
      "FIR + SMC\n  on the base move and cases 1-3b (%d noise seed(s), worst reported)\n",
      frf.c_str(), s.ripple_places, s.ripple_pitch_m * 1e3, s.seeds);
  std::vector<SweepRow> rows;
  const auto secs = host::run_with_progress(
      variants.size(),
      [&](std::size_t i) {
        rows.push_back(sweep_one(s, variants[i]));
        return rows.back().fails.empty();
      },
      [&](std::size_t i) { return variants[i].name; });
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].seconds = secs[i];
  std::printf(
      "\n  %-14s | %-5s | %5s %4s %6s %2s %6s | %5s %5s %5s | %-11s | %-9s | %-11s | %-11s | %-11s | %-11s | "
      "%-11s | %6s | "
      "%s\n",
      "variant", "Kp", "k/Kp", "tau", "band", "S", "|F|", "ILC", "cold", "fixed", "cycle 10", "SMC", "base",
      "case 1", "case 2", "case 3a", "case 3b", "margin", "result");
  std::printf(
      "  %-14s | %-5s | %5s %4s %6s %2s %6s | %5s %5s %5s | %-11s | %-9s | %-11s | %-11s | %-11s | %-11s | "
      "%-11s | %6s "
      "|\n",
      "", "1/s", "", "ms", "Hz", "", "", "met", "met", "met", "max/t_s", "f_max/dlt", "over/t_s", "over/t_s",
      "over/t_s", "over/t_s", "over/t_s", "");
  const auto pair = [](double a, double b) {
    static char buf[8][16];
    static int i = 0;
    i = (i + 1) % 8;
    std::snprintf(buf[i], 16, "%5.1f/%-5.1f", a, b);
    return buf[i];
  };
  for (const auto& r : rows) {
    char smc[16];
    std::snprintf(smc, sizeof smc, "%3.0f/%-2.0f %s", r.smc.f_max, r.smc.delta, r.smc_adapted ? "*" : " ");
    std::printf(
        "  %-14s | %3.0f %s | %5.2f %4.1f %6.1f %2zu %6.3f | %5d %5d %5d | %s | %-9s | %s | %s | %s | %s | "
        "%s | %6.2f | "
        "%s\n",
        r.name.c_str(), r.kp, r.kp != s.kp ? "*" : " ", r.ilc.k_ratio,
        static_cast<double>(r.ilc.tau_samples) * r.period_s * 1e3, r.ilc.cutoff_hz, r.ilc.sections,
        r.ilc.worst_factor, r.first_designed, r.first_cold, r.first_fixed,
        pair(r.c10.max_err_um, r.c10.settle_ms), smc, pair(r.cases[0].overshoot_um, r.cases[0].settle_ms),
        pair(r.cases[1].overshoot_um, r.cases[1].settle_ms),
        pair(r.cases[2].overshoot_um, r.cases[2].settle_ms),
        pair(r.cases[3].overshoot_um, r.cases[3].settle_ms),
        pair(r.cases[4].overshoot_um, r.cases[4].settle_ms), check_margin(r.cases),
        r.fails.empty() ? "pass" : "FAIL");
  }
  const std::size_t failed = host::print_failures(rows);
  std::printf(
      "  ILC met: the first cycle meeting 8 um / 3 ms / 20 um (-1: not in 40) of the designed ILC, "
      "warm-started\n"
      "  with what it learns in %u cycles on the variant's FRF (design::ilc_model_learned); cold: the same\n"
      "  design from v^ = 0; fixed: the nominal stage's design (k/Kp %.2f, tau %.1f ms, %.0f Hz) from v^ = "
      "0\n"
      "  on the same variant; S: the band's sections.\n"
      "  Criteria (the procedure's goals): ILC met by cycle 10; base and cases 1-3b within 12 um overshoot "
      "and 5 ms\n"
      "  (5 um-settling), the worst move of each case. SMC: the check in motion's choice (U / counts;\n"
      "  *: adapted from %.0f / %.0f, the layer scaled with the loop period, because a case failed with\n"
      "  it). Kp: the procedure's (*: lowered by a quarter, which failed less). margin: the smallest ratio "
      "of\n"
      "  a limit (12 um, 5 ms) to what a case reached (1: a case at its limit)\n",
      s.ilc_warm_cycles > 0 ? s.ilc_warm_cycles : kSweepWarmCycles, s.ilc_k_ratio,
      static_cast<double>(s.ilc.tau_samples) * s.period_s() * 1e3, s.ilc.cutoff_hz, s.smc.f_max, s.smc.delta);
  std::printf("  %zu of %zu variants pass\n", rows.size() - failed, rows.size());
  print_harder(s);
  if (!csv_dir.empty()) {
    std::ostringstream o;  // written whole and checked below
    o << "variant,rate_hz,kp,k_ratio,tau_samples,cutoff_hz,sections,worst_factor,ilc_met,cold_met,fixed_met,"
         "smc_f_max,smc_delta,nominal_smc_fails";
    for (const char* c : {"base", "c1", "c2", "c3a", "c3b"})
      o << ',' << c << "_over_um," << c << "_settle_ms";
    o << ",margin,pass\n";
    for (const auto& r : rows) {
      o << '"' << r.name << "\"," << 1.0 / r.period_s << ',' << r.kp << ',' << r.ilc.k_ratio << ','
        << r.ilc.tau_samples << ',' << r.ilc.cutoff_hz << ',' << r.ilc.sections << ',' << r.ilc.worst_factor
        << ',' << r.first_designed << ',' << r.first_cold << ',' << r.first_fixed << ',' << r.smc.f_max << ','
        << r.smc.delta << ',' << r.nominal_smc_fails;
      for (const auto& c : r.cases) o << ',' << c.overshoot_um << ',' << c.settle_ms;
      o << ',' << check_margin(r.cases) << ',' << (r.fails.empty() ? 1 : 0) << "\n";
    }
    host::write_or_exit("ptp_paper1", std::filesystem::path(csv_dir) / "sweep1.csv", o.str());
    std::printf("\nsweep table written to %s/sweep1.csv\n", csv_dir.c_str());
    host::run_plot_script("ptp_paper1", PTP_SOURCE_DIR, "plot_sweep1.py", csv_dir);
  }
  return failed == 0 ? 0 : 1;
}

/// P + ILC (10 cycles) at places of the travel, for each scalar type. The encoder's count at
/// the stage's zero moves (Setup::origin_counts: the same physics, only the counts change): every
/// figure must equal the origin's, the learned signal sample for sample. Then the stage itself
/// at the place (its cogging and ripple there): the same quality of result. Exit 0 when every
/// encoder offset gives the origin's result exactly.
template <class T>
int print_offsets_of(const Setup& s, const char* name) {
  const auto at0 = ilc_at<T>(s, 0, 0.0);
  int differ = 0;
  const auto row = [&](const char* kind, double mm, const IlcResult<T>& r, bool compare) {
    const Metrics& c10 = r.cycles.back();
    bool same = true;
    for (std::size_t c = 0; c < r.cycles.size(); ++c)
      same = same && r.cycles[c].max_err_um == at0.cycles[c].max_err_um &&
             r.cycles[c].overshoot_um == at0.cycles[c].overshoot_um &&
             r.cycles[c].settle_ms == at0.cycles[c].settle_ms;
    same = same && r.vhat_units == at0.vhat_units;
    if (compare && !same) ++differ;
    std::printf(
        "  %-7s %-8s %10.0f mm | cycle 1 max %7.1f um | cycle 10 max %5.1f um, overshoot %4.1f um, "
        "settle %4.1f ms | targets by cycle %2d | %s\n",
        name, kind, mm, r.cycles.front().max_err_um, c10.max_err_um, c10.overshoot_um, c10.settle_ms,
        first_meeting(r.cycles), compare ? (same ? "= origin, bit for bit" : "DIFFERS") : "");
  };
  row("counts", 0.0, at0, false);
  for (const std::int64_t o : {std::int64_t{40000}, std::int64_t{200000}, std::int64_t{-200000},
                               std::int64_t{2000000}, std::int64_t{-2000000}, (std::int64_t{1} << 31) - 2000})
    row("counts", static_cast<double>(o) * kCount * 1e3, ilc_at<T>(s, o, 0.0), true);
  for (const double m : {0.02, 0.1, -0.1, 1.0, -1.0}) row("stage", m * 1e3, ilc_at<T>(s, 0, m), false);
  return differ;
}
int print_offsets(const Setup& s) {
  std::printf(
      "P + ILC, the base move, 10 cycles, at places of the travel. 'counts': the encoder's count at the\n"
      "stage's zero moves, the physics do not (2^31 - 2000 counts: the move crosses the int32 wrap);\n"
      "'stage': the stage itself is there (its cogging and ripple at that place)\n");
  const int differ = print_offsets_of<Q16>(s, "Q15.16") + print_offsets_of<float>(s, "float") +
                     print_offsets_of<double>(s, "double");
  std::printf("%s\n", differ == 0 ? "every place of the travel: the origin's result, bit for bit"
                                  : "FAILED: a place of the travel gives another result");
  return differ == 0 ? 0 : 1;
}

}  // namespace

/// The run's verdict: the procedure of --sweep (sweep_one) on the machine as given, one line per
/// criterion, and what it adapted. Returns the number of criteria missed.
std::size_t print_verdict(const Setup& s) {
  const SweepRow v = sweep_one(s, Variant{"this machine"});
  std::vector<std::pair<bool, std::string>> rows;
  char b[240];
  std::snprintf(b, sizeof b, "the ILC designed from the FRF (choose_ilc: %s)", ptp::to_string(v.ilc.status));
  rows.emplace_back(!ptp::is_error(v.ilc.status), b);
  std::snprintf(b, sizeof b,
                "the ILC targets (over <= 8 um, t_s <= 3 ms, max <= 20 um) met by cycle 10 (cycle %d)",
                v.first_designed);
  rows.emplace_back(v.first_designed > 0 && v.first_designed <= 10, b);
  if (v.frozen_at > 0)
    std::snprintf(b, sizeof b,
                  "the ILC's learning stable over %d cycles (the divergence guard TRIPPED at cycle %d)",
                  kProcedureCycles, v.frozen_at);
  else
    std::snprintf(b, sizeof b, "the ILC's learning stable over %d cycles (the divergence guard not tripped)",
                  kProcedureCycles);
  rows.emplace_back(v.frozen_at == 0, b);
  for (std::size_t i = 0; i < v.cases.size(); ++i) {
    if (!v.cases_run) {
      std::snprintf(b, sizeof b, "P + FIR + SMC, %s: not run (no ILC design to learn from)", kCaseNames[i]);
      rows.emplace_back(false, b);
      continue;
    }
    std::snprintf(b, sizeof b, "P + FIR + SMC, %s: within %.0f um and %.0f ms (%.1f um, %.1f ms)",
                  kCaseNames[i], kCheckOvershootUm, kCheckSettleMs, v.cases[i].overshoot_um,
                  v.cases[i].settle_ms);
    rows.emplace_back(!check_fails(v.cases[i]), b);
  }
  std::size_t missed = 0;
  std::printf("\nVerdict (the procedure of --sweep on this machine, docs/paper1.md):\n");
  for (const auto& [pass, what] : rows) {
    std::printf("  %s  %s\n", pass ? "pass" : "FAIL", what.c_str());
    missed += pass ? 0u : 1u;
  }
  for (const auto& f : v.fails)  // anything else the procedure reported (a failed fit)
    if (f.rfind("ILC", 0) != 0 && f.find("beyond 12 um") == std::string::npos &&
        f.find("not run") == std::string::npos) {
      std::printf("  FAIL  %s\n", f.c_str());
      ++missed;
    }
  if (v.kp != s.kp || v.smc_adapted)
    std::printf("  adapted: Kp %.0f 1/s (the machine's %.0f), SMC f_max %.0f U, delta %.0f counts\n", v.kp,
                s.kp, v.smc.f_max, v.smc.delta);
  if (missed == 0)
    std::printf("  verdict: pass (%zu criteria)\n", rows.size());
  else
    std::printf("  verdict: FAIL (%zu criteria missed): exit 1\n", missed);
  return missed;
}

int main(int argc, char** argv) {
  Setup s;
  host::DemoArgs args;
  bool sweep = false, offsets = false, print_keys = false;
  const int rc = host::parse_demo_args(
      "ptp_paper1", argc, argv, args,
      [&](const std::string& a, auto, std::string&) {
        if (a == "--offsets") return offsets = true;
        if (a == "--keys") return print_keys = true;
        if (a != "--sweep") return false;
        sweep = true;
        return true;
      },
      [] { (void)usage(0); });
  if (rc >= 0) return rc;
  if (print_keys) {  // the keys' table of docs/paper1.md, from DemoKeys' field list
    std::ostringstream out;
    host::field_rows<DemoKeys>(out);
    std::fputs(out.str().c_str(), stdout);
    return 0;
  }
  host::ParamSet& ps = args.params;
  std::string err;
  if (args.quick) (void)ps.parse_line("run.seeds = 1", "--quick", err);
  const std::string& csv_dir = args.csv_dir;
  const std::string& json_file = args.json_file;
  if (!apply_params(ps, s, err)) {
    std::fprintf(stderr, "ptp_paper1: %s\n", err.c_str());
    return 2;
  }
  if (const auto unknown = ps.unused(); !unknown.empty()) {  // a typo must not run the nominal plant
    for (const auto& u : unknown) std::fprintf(stderr, "ptp_paper1: unknown parameter %s\n", u.c_str());
    std::fprintf(stderr, "ptp_paper1: the keys are listed in docs/machine.md and docs/paper1.md\n");
    return 2;
  }
  if (sweep) return run_sweep(s, csv_dir);
  if (offsets) return print_offsets(s);

  std::printf(
      "ptp_paper1: Wu, Xiong, Lee, Ding on the simulated stage (m %.1f kg, kv %.0f N s/m, kvi %.0f 1/s, %.0f "
      "Hz filter,\n"
      "  Coulomb %.1f / breakaway %.1f N, Kp %.0f 1/s = %.4f U/count); base move %.1f mm in %.0f ms; %d "
      "noise seed(s)\n",
      s.plant.mass, s.plant.kv, s.plant.kvi, s.plant.lowpass_hz, s.plant.friction.coulomb,
      s.plant.friction.breakaway, s.kp, s.kp_units(), s.distance * 1e3, s.duration * 1e3, s.seeds);
  std::printf(
      "  loop %.0f Hz; ILC cycle %.0f ms (%zu samples), pre-roll %.0f ms; our FIR window n1 %zu, n2 %zu\n",
      1.0 / s.period_s(), s.cycle_s * 1e3, s.cycle(), s.pre_roll_s * 1e3, s.fir_n1, s.fir_n2);

  print_ilc_design(s, ilc_design(s));
  const IlcTables il = ilc_tables(s);
  print_p_only_and_ilc(s, il);
  const Table2 t = table2(s, il.ours);
  print_table2(t);
  const FirCases f = fir_cases(s, il.ours, t);
  print_fir_smc(s, f);
  const ScalarRuns sr = scalar_runs(s, f);
  print_scalar_types(sr, f);
  if (!csv_dir.empty()) write_csv(csv_dir, il, t, f);
  if (!json_file.empty()) write_json(json_file, s, il, t, f, sr);
  // one verdict per run: 0 pass, 1 a criterion missed, 2 bad input
  return print_verdict(s) == 0 ? 0 : 1;
}
