// SPDX-License-Identifier: MIT
// ptp_tune ilc: FRF points -> the exact convergence region, k, tau and the learning band (paper 1,
// eqs. 9-12), or with --move the design chosen by its predicted error (design::choose_ilc).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"
#include "tune_lib.hpp"

namespace tune {
namespace {

/// The FRF rows to design from: all of them for a model's FRF; for a measured one (a `trusted` or a
/// `coherence` column, as ptp_tune frf writes) those trusted at `coherence_min`.
Table trusted_rows(const Table& in, double coherence_min, std::vector<double>& left_out) {
  const int ci = in.index("coherence");
  if (ci < 0) return in;
  Table t;
  t.names = in.names;
  t.cols.resize(in.cols.size());
  const auto& coh = in.cols[static_cast<std::size_t>(ci)];
  for (std::size_t i = 0; i < in.rows(); ++i) {
    if (!(coh[i] >= coherence_min)) {
      left_out.push_back(in.col("freq_hz")[i]);
      continue;
    }
    for (std::size_t c = 0; c < in.cols.size(); ++c) t.cols[c].push_back(in.cols[c][i]);
  }
  return t;
}

void header(const IlcResult& r, const IlcMove& mv, Header& h) {
  if (!r.has_choice) {
    h.line(
        "// ILC (eqs. 9-12 on the logged FRF): k from eq. 11 at the lowest frequency, tau with the widest "
        "exact band.");
    h.num("kIlcK", r.best.k)
        .num("kIlcTauSamples", r.best.tau)
        .num("kIlcBandHz", r.best.band9, "eq. 9 holds below this");
    return;
  }
  const auto& c = r.choice;
  h.line(
      "// ILC chosen for the move (ptp::design::choose_ilc on the logged FRF): the smallest predicted "
      "error "
      "after\n// 10 cycles among the designs whose exact factor |1 - Q(1 - G^)| stays <= 1.0025 at every "
      "point.");
  h.num("kIlcK", c.k)
      .num("kIlcTauSamples", static_cast<double>(c.tau_samples))
      .num("kIlcBandHz", c.cutoff_hz, "the zero-phase band's cut-off (IlcParams::cutoff_hz)")
      .line("inline constexpr unsigned kIlcSections = " + std::to_string(c.sections) +
            ";  // the band's sections: ptp::Ilc<T, N, kIlcSections>")
      .line("inline constexpr unsigned kIlcCycleSamples = " + std::to_string(r.cycle_samples) +
            ";  // IlcParams::cycle_samples, with N >= it")
      .line("inline constexpr unsigned kIlcWindowSamples = " + std::to_string(c.window_samples) +
            ";  // IlcParams::window_samples: the samples that learn (0: the whole cycle)");
  if (c.taps > 1)
    h.line("// the learning filter (a model-inverse FIR fitted to the FRF, alpha " + fmt(c.alpha) +
           "): copy into IlcParams::learning_shape\n// (the rest 0), with ptp::Ilc<T, N, kIlcSections, "
           "ptp::ilc::InPlace, kIlcLearningTaps>")
        .line("inline constexpr unsigned kIlcLearningTaps = " + std::to_string(c.taps) + ";")
        .line("inline constexpr double kIlcLearningShape[" + std::to_string(c.taps) + "] = {" +
              join(std::vector<double>(c.shape.begin(), c.shape.begin() + static_cast<long>(c.taps))) + "};");
  if (r.warm.empty()) return;
  const std::string w = join(r.warm);
  h.line("// the warm start: what this design learns in " + std::to_string(mv.warm_cycles) +
         " cycles on the logged FRF's linear model")
      .line("// (ptp::design::ilc_model_learned); ilc.preload(kIlcWarmStart) before the first cycle")
      .line("inline constexpr double kIlcWarmStart[" + std::to_string(r.warm.size()) + "] = {" + w + "};");
}

std::string report(const IlcResult& r, const IlcMove& mv) {
  std::string s;
  if (r.has_choice) {
    const auto& c = r.choice;
    if (c.taps > 1)
      s += "Eq. 4's best design is predicted to miss the targets, so the design is a learning filter of " +
           std::to_string(c.taps) + " taps (k sum_i shape[i] e(t + tau - i), fitted to " + fmt(c.alpha) +
           " / P on the FRF: kIlcLearningShape).\n\n";
    s += "Chosen for the move (" + fmt(mv.distance) + " in " + fmt(mv.duration_s) + " s, cycle of " +
         std::to_string(r.cycle_samples) + " samples): k = " + fmt(c.k) + " (k/Kp " + fmt(c.k_ratio) +
         "), tau = " + std::to_string(c.tau_samples) + " samples, band " + fmt(c.cutoff_hz) + " Hz with " +
         std::to_string(c.sections) + " section(s); worst |F| " + fmt(c.worst_factor) + " at " +
         fmt(c.worst_factor_hz) + " Hz; predicted max error: P only " + fmt(c.p_only_max) +
         ", after 10 cycles " + fmt(c.move_max) + " during the move and " + fmt(c.settle_max) +
         " from 3 ms after it (" + std::to_string(c.candidates) +
         " designs within the bound). The prediction is linear: check " + "the cycles on the machine.\n\n";
    s += c.window_samples > 0
             ? "Learning window: the first " + std::to_string(c.window_samples) +
                   " samples of the cycle learn (kIlcWindowSamples: the move and " + fmt(mv.learn_after_s) +
                   " s after it settles); beyond, the P loop holds the axis and v^ is kept (the prediction "
                   "above is the whole cycle's).\n\n"
             : "Learning window: the whole cycle.\n\n";
    if (!r.warm.empty())
      s += "Warm start: what the design learns in " + std::to_string(mv.warm_cycles) +
           " cycles on the FRF's model is in kIlcWarmStart (Ilc::preload); the machine then learns "
           "what the model misses.\n\n";
  }
  s += "Kp|G| = 1 at " + fmt(r.unity_hz) +
       " Hz: eq. 10 is valid only well below it.\n\n| tau | k (eq. 11) | eq. 9 band Hz | eq. 10 band "
       "Hz | |G^| at the lowest f |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& row : r.rows)
    s += "| " + std::to_string(row.tau) + " | " + fmt(row.k) + " | " + fmt(row.band9) + " | " +
         fmt(row.band10) + " | " + fmt(row.factor_low) + " |\n";
  return s + "\nRecommended: tau = " + std::to_string(r.best.tau) + " samples, k = " + fmt(r.best.k) +
         ", a zero-phase band at or below " + fmt(r.best.band9) +
         " Hz (check |1 - Q(1 - G^)| <= 1 with ptp::design::worst_factor).\n";
}

std::string plot(const IlcResult& r) {
  std::string s = "tau,band9_hz,band10_hz\n";
  for (const auto& row : r.rows)
    s += std::to_string(row.tau) + "," + fmt(std::isfinite(row.band9) ? row.band9 : -1) + "," +
         fmt(std::isfinite(row.band10) ? row.band10 : -1) + "\n";
  return s;
}

void run(Run& run) {
  const Options& o = run.opt;
  IlcMove mv;
  const bool with_move = o.has("move");
  if (with_move) {
    mv.distance = o.num("move", 0);
    mv.duration_s = o.num("move-s", 0, true);
    if (o.has("pre-roll"))  // before 0.2 a sample count; a time now, never silently ignored
      throw Stop{2, "--pre-roll N (samples) is now --pre-roll-s T (seconds)"};
    mv.pre_roll_s = o.num("pre-roll-s", 0.020);
    mv.cycle_s = o.num("cycle-s", 0);
    mv.move_tolerance = o.num("move-tol", 0);
    mv.settle_tolerance = o.num("settle-tol", 0);
    mv.warm_cycles = static_cast<unsigned>(o.whole("warm-cycles", 40, 0, 1000));
    mv.learning_taps = static_cast<std::size_t>(o.whole("learning-taps", 1, 1, 16));
    mv.learn_after_s = o.ranged("learn-after-s", 0.060, 0.0, 1.0);
  }
  const double period = o.ranged("period", 1e-3, 1e-6, 1.0);
  // a measured FRF (ptp_tune frf) says which points to trust: the others are left out here
  const double coherence_min = o.ranged("coherence", 0.9, 0.01, 0.999);
  std::vector<double> left_out;  // their frequencies
  const Table t = trusted_rows(run.table, coherence_min, left_out);
  if (!left_out.empty())
    run.out.report += std::to_string(left_out.size()) + " of " + std::to_string(run.table.rows()) +
                      " FRF points left out (coherence below " + fmt_g(coherence_min) +
                      "): " + join(left_out) + " Hz.\n\n";
  // the FRF must be one the design can use: positive magnitudes, frequencies below Nyquist,
  // enough points over the band (the design's band is checked against its end below)
  const auto& fq = t.col("freq_hz");
  const auto& mag = t.col("magnitude");
  double f_lo = 0.0, f_hi = 0.0;
  char b[400];
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (!(fq[i] > 0.0) || !(fq[i] < 0.5 / period) || !(mag[i] > 0.0)) {
      std::snprintf(
          b, sizeof b,
          ", row %zu: freq_hz %g, magnitude %g: a point needs 0 < freq_hz < %g (Nyquist at --period "
          "%g s) and magnitude > 0",
          i + 1, fq[i], mag[i], 0.5 / period, period);
      throw Stop{2, run.in + b};
    }
    f_lo = i == 0 ? fq[i] : std::min(f_lo, fq[i]);
    f_hi = std::max(f_hi, fq[i]);
  }
  if (t.rows() < 8 || f_hi < 10.0 * f_lo) {
    std::snprintf(b, sizeof b,
                  ": %zu FRF points over %g-%g Hz: the design needs at least 8 points over a decade or more "
                  "(measure from well below the loop's bandwidth to near Nyquist)",
                  t.rows(), f_lo, f_hi);
    throw Stop{2, run.in + b};
  }
  const double kp = o.ranged("kp", 0, 1e-12, 1e12, false, true);
  const auto r =
      tune_ilc(t, kp, period, static_cast<int>(o.whole("max-tau", 10, 0, 1000)), with_move ? &mv : nullptr);
  if (!r.error.empty()) throw Stop{2, run.in + ": " + r.error};
  if (const double band = r.has_choice ? r.choice.cutoff_hz : r.best.band9;
      std::isfinite(band) && band > f_hi) {
    std::snprintf(b, sizeof b,
                  ": the design's learning band reaches %g Hz, beyond the FRF's last point at %g Hz: measure "
                  "the FRF up to the band",
                  band, f_hi);
    throw Stop{2, run.in + b};
  }
  // a design whose learning band covers points left out for their coherence interpolates there: a
  // hole wider than a third of an octave inside the band is refused, a narrower one said. For a
  // move, the band starts at its cycle's lowest frequency 1 / cycle: a cycle holds nothing slower.
  if (const double band = r.has_choice ? r.choice.cutoff_hz : r.best.band9; !left_out.empty()) {
    const double f_cycle =
        with_move && r.cycle_samples > 0 ? 1.0 / (static_cast<double>(r.cycle_samples) * period) : 0.0;
    const auto& fq2 = t.col("freq_hz");
    double widest = 1.0, from = 0.0, to = 0.0;
    for (std::size_t i = 1; i < fq2.size() && fq2[i - 1] < band; ++i) {
      // a hole: trusted neighbours with a point left out between them (not the grid's own spacing)
      const bool hole = std::any_of(left_out.begin(), left_out.end(),
                                    [&](double f) { return f > fq2[i - 1] && f < fq2[i]; });
      if (hole && fq2[i] > f_cycle && fq2[i] / fq2[i - 1] > widest)
        widest = fq2[i] / fq2[i - 1], from = fq2[i - 1], to = fq2[i];
    }
    std::size_t inside = 0, below = 0;
    for (double f : left_out) {
      inside += f >= f_cycle && f < band ? 1u : 0u;
      below += f < f_cycle ? 1u : 0u;
    }
    if (below > 0)
      run.out.report += std::to_string(below) +
                        " point(s) left out lie below the cycle's lowest frequency (" + fmt(f_cycle) +
                        " Hz): the design does not need them.\n\n";
    if (inside > 0 && widest > 1.26) {
      std::snprintf(b, sizeof b,
                    ": the design's learning band (up to %g Hz) needs the FRF between %g and %g Hz, where no "
                    "point reaches coherence %g: nothing written. Measure again there (more amplitude, a "
                    "longer log, a slow motion against friction)",
                    band, from, to, coherence_min);
      throw Stop{3, run.in + b};
    }
    if (inside > 0)
      run.out.report += "The learning band (up to " + fmt(band) + " Hz) holds " + std::to_string(inside) +
                        " point(s) left out; the design interpolates between their trusted neighbours.\n\n";
  }
  if (r.has_choice && r.choice.status == ptp::Status::warn_targets_missed) {  // its own verdict
    std::snprintf(b, sizeof b,
                  ": the best design (k %g, tau %zu, band %g Hz) is predicted to miss the targets after 10 "
                  "cycles: %g during the move (--move-tol %g), %g after it (--settle-tol %g): nothing "
                  "written. Raise --kp (the P loop's bandwidth), lengthen the move, or relax the tolerances",
                  r.choice.k, r.choice.tau_samples, r.choice.cutoff_hz, r.choice.move_max,
                  mv.move_tolerance > 0 ? mv.move_tolerance : 0.01 * std::fabs(mv.distance),
                  r.choice.settle_max,
                  mv.settle_tolerance > 0 ? mv.settle_tolerance : 0.0025 * std::fabs(mv.distance));
    throw Stop{3, run.in + b};
  }
  header(r, mv, run.out.header);
  run.out.report += report(r, mv);
  run.out.plot = plot(r);
}

}  // namespace

const Command& ilc_command() {
  static const Command c{
      "ilc",
      "ptp_tune ilc: FRF points -> exact convergence region, recommended k, tau and learning band (eqs. "
      "9-12)\n"
      "  --in FILE     columns freq_hz, magnitude, phase_rad of G = position / velocity command (controller "
      "units)\n"
      "  --kp KP       the P gain in the same units;  --period T (0.001 s);  --max-tau N (10 samples)\n"
      "  --move D --move-s T   the move to learn (D in the FRF's position unit, T in s): k, tau and the "
      "band\n"
      "                chosen by the predicted error after 10 cycles (ptp::design::choose_ilc, |F| <= "
      "1.0025)\n"
      "  --pre-roll-s T (0.02)  --cycle-s T (pre-roll + move + 0.1 s; IlcParams::cycle_samples, at most "
      "1024)\n"
      "  --move-tol E (1 % of D)  --settle-tol E (0.25 % of D, from 3 ms after the move)\n"
      "  --warm-cycles N (40)  the warm start kIlcWarmStart: what the design learns in N cycles on the "
      "FRF's\n"
      "                model (ptp::design::ilc_model_learned, for Ilc::preload); 0: none\n"
      "  --coherence G (0.9)  a measured FRF (ptp_tune frf, a coherence column): points below G are left "
      "out\n"
      "  --learning-taps M (1)  where eq. 4's best misses the targets, try learning filters of up to M "
      "taps\n"
      "                (a model-inverse FIR fitted to the FRF; header kIlcLearningShape)\n"
      "  --learn-after-s T (0.06)  the learning window kIlcWindowSamples: learn the move and T s after\n"
      "                it settles (3 ms after its end; about 3 / the drive's velocity-integral corner);\n"
      "                beyond, the P loop holds the axis and nothing is learned. 0: the whole cycle",
      {"kp", "period", "max-tau", "move", "move-s", "pre-roll-s", "pre-roll", "cycle-s", "move-tol",
       "settle-tol", "warm-cycles", "coherence", "learning-taps", "learn-after-s"},
      {"freq_hz", "magnitude", "phase_rad"},
      run};
  return c;
}

}  // namespace tune
