// SPDX-License-Identifier: MIT
// ptp_paper1 — reproduces Wu, Xiong, Lee, Ding on the simulated linear-motor stage:
// P only, P + look-ahead ILC (Fig. 5), the FIR fitted to the ILC for n2 = 0..6 (Fig. 6,
// Table 2), P + FIR + SMC on the base move and the robustness cases 1, 2, 3a, 3b, 4, and
// the same loops in float and fixed point. Prints paper-vs-ours tables.
//
//   ptp_paper1 [--config FILE] [--set key=value]... [--csv DIR] [--json FILE] [--quick] [--sweep]
//
// Parameter keys: docs/paper1.md ("Parameters"). Units: see examples/paper1/scenario.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ptp/design/ilc_design.hpp>
#include <ptp/sim/frf.hpp>

#include "../common/checked.hpp"
#include "../common/host_io.hpp"
#include "../common/machine.hpp"
#include "../common/param_keys.hpp"
#include "scenario.hpp"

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

double ringing_period_ms(const Trace& tr, double after) {
  std::vector<double> peaks;
  for (std::size_t k = 1; k + 1 < tr.x.size(); ++k)
    if (tr.t[k] > after && tr.x[k] > tr.x[k - 1] && tr.x[k] >= tr.x[k + 1] && tr.x[k] > tr.xr[k])
      peaks.push_back(tr.t[k]);
  if (peaks.size() < 2) return NAN;
  return (peaks[1] - peaks[0]) * 1e3;
}

// --- the two FIR + SMC configurations ------------------------------------------------------------
enum class Config { ours, paper };

template <class T>
Trace run_config(Config c, const Setup& s, const std::vector<double>& coeffs, const Moves& mv, double t_end,
                 std::uint64_t seed, const ptp::sim::DisturbanceParams* dist = nullptr) {
  if (c == Config::paper) {
    Setup sp = s;
    sp.smc.f_max = 100.0;  // Table 1
    return run_paper_fir<T>(sp, coeffs, mv, t_end, seed, dist);
  }
  return run_our_fir<T>(s, coeffs, mv, t_end, seed, dist);
}

struct CaseResult {
  Metrics m;
  Trace trace;  // seed 1
};

/// Worst metrics over seeds and over the moves of the sequence.
template <class T>
CaseResult run_case(Config c, const Setup& s, const std::vector<double>& coeffs, const Moves& mv,
                    double t_end) {
  CaseResult r;
  r.m = worst_over_seeds(
      s, mv, t_end, [&](std::uint64_t seed) { return run_config<T>(c, s, coeffs, mv, t_end, seed); },
      &r.trace);
  return r;
}

/// Case 4: a hammer blow while holding at the target; max deviation and recovery within 5 um.
struct ImpactResult {
  Metrics m;  // overshoot of the move, settle = recovery after the blow, max_err = deviation
  Trace trace;
};
template <class T>
ImpactResult run_impact(Config c, const Setup& s, const std::vector<double>& coeffs, const Moves& mv,
                        double t_end, double t_hit) {
  ImpactResult r;
  for (int seed = 1; seed <= s.seeds; ++seed) {
    auto d = seeded(s, static_cast<std::uint64_t>(seed)).disturbance;
    d.impulse_time = t_hit;
    d.impulse_force = 200.0;  // N, for 2 ms: 0.4 N s, ~50 mm/s kick on 7.9 kg
    d.impulse_duration = 0.002;
    Trace tr = run_config<T>(c, s, coeffs, mv, t_end, static_cast<std::uint64_t>(seed), &d);
    const auto k0 = s.samples(t_hit);
    std::vector<double> after(tr.e.begin() + static_cast<long>(k0), tr.e.end());
    Metrics m;
    m.overshoot_um = segment_metrics(tr, mv, 0, t_hit).overshoot_um;
    m.max_err_um = ptp::sim::max_abs(after) * 1e6;
    m.settle_ms = ptp::sim::settle_time(after, s.period_s(), 0.0, 5e-6) * 1e3;
    r.m = worst(r.m, m);
    if (seed == 1) r.trace = std::move(tr);
  }
  return r;
}

void write_trace(const std::filesystem::path& dir, const char* name, const Trace& tr) {
  std::vector<double> xr_um, x_um, e_um;
  for (std::size_t i = 0; i < tr.x.size(); ++i) {
    xr_um.push_back(tr.xr[i] * 1e6);
    x_um.push_back(tr.x[i] * 1e6);
    e_um.push_back(tr.e[i] * 1e6);
  }
  host::Csv csv;
  csv.col("t_s", tr.t)
      .col("xr_um", xr_um)
      .col("x_um", x_um)
      .col("e_um", e_um)
      .col("u_fb_U", tr.u_fb)
      .col("u_ff_U", tr.u_ff)
      .col("u_smc_U", tr.u_smc);
  if (!csv.write(dir / (std::string(name) + ".csv"))) std::fprintf(stderr, "cannot write %s.csv\n", name);
}

void json_metrics(host::Json& j, const char* key, const Metrics& m) {
  j.begin_object(key)
      .num("overshoot_um", m.overshoot_um)
      .num("settle_ms", m.settle_ms)
      .num("max_err_um", m.max_err_um)
      .end_object();
}

/// The ILC cycle (a time) has to hold the pre-roll, the longest move learned (the base move or
/// the held-out one) and 20 ms of rest, and fit the Ilc's capacity at the loop rate; a move has
/// to span at least 5 samples for the look-ahead to shape it. Each limit names the keys that
/// set it.
bool check_timing(host::ParamSet& ps, const Setup& s, std::string& err) {
  const double T = s.period_s(),
               longest =
                   std::max({s.duration, kHeldOutDuration, s.has_friction_term() ? s.friction_move_s : 0.0});
  const double pre = s.pre_roll_s, cycle = s.cycle_s;
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  const auto given = [&](const char* key, double v) {
    return std::string(key) + " = " + num(v) + " (" + ps.where(key) + ")";
  };
  if (pre + longest + 0.020 > cycle + 1e-12) {
    err = given("ilc.cycle_ms", cycle * 1e3) + " is too short for " + given("move.pre_roll_ms", pre * 1e3) +
          ", the longest move learned (" + num(longest * 1e3) +
          " ms: " + given("move.duration_ms", s.duration * 1e3) + ", the held-out move " +
          num(kHeldOutDuration * 1e3) + ", " + given("friction.move_ms", s.friction_move_s * 1e3) +
          ") and 20 ms of rest";
    return false;
  }
  if (s.cycle() > kIlcCapacity) {
    err = given("ilc.cycle_ms", cycle * 1e3) + " at " + given("loop.rate_hz", 1.0 / T) + " is " +
          std::to_string(s.cycle()) + " samples, beyond the ILC's capacity of " +
          std::to_string(kIlcCapacity) + "; at most " +
          num(std::floor(static_cast<double>(kIlcCapacity) / cycle)) + " Hz";
    return false;
  }
  if (s.duration < 5.0 * T) {
    err = given("move.duration_ms", s.duration * 1e3) + " spans fewer than 5 samples at " +
          given("loop.rate_hz", 1.0 / T) + ": the look-ahead cannot shape it";
    return false;
  }
  if (s.pre_roll() < std::max<std::size_t>(s.ilc.tau_samples, s.fir_n2)) {
    err = given("move.pre_roll_ms", pre * 1e3) + " is " + std::to_string(s.pre_roll()) +
          " samples, fewer than the look-ahead (ilc.tau_samples = " + std::to_string(s.ilc.tau_samples) +
          ", the FIR's n2 = " + std::to_string(s.fir_n2) +
          "): the learned signal could not act before the move";
    return false;
  }
  return true;
}

bool apply_params(host::ParamSet& ps, Setup& s, std::string& err) {
  auto& p = s.plant;
  // the machine description's loop rate (docs/machine.md) first: the per-sample defaults (the SMC,
  // the ILC's look-ahead) are carried to its period, then the keys given override them
  double rate_hz = 1.0 / s.period_s();
  if (!host::read_loop_rate(ps, rate_hz, rate_hz, err)) return false;
  if (rate_hz != 1.0 / s.period_s()) s.set_period(1.0 / rate_hz);
  double enc_um = p.encoder.resolution * 1e6, dist_mm = s.distance * 1e3, dur_ms = s.duration * 1e3;
  double pre_ms = s.pre_roll_s * 1e3, cycle_ms = s.cycle_s * 1e3, ripple_mm = s.ripple_pitch_m * 1e3;
  int warm = static_cast<int>(s.ilc_warm_cycles);
  double fr_mm = s.friction_move_m * 1e3, fr_ms = s.friction_move_s * 1e3,
         fr_band = s.friction_band_m_s * 1e3;
  const bool ok =
      ps.get("plant.mass", p.mass, err) && ps.get("plant.damping", p.damping, err) &&
      ps.get("plant.kv", p.kv, err) && ps.get("plant.kvi", p.kvi, err) &&
      ps.get("plant.lowpass_hz", p.lowpass_hz, err) && ps.get("plant.force_limit", p.force_limit, err) &&
      ps.get_int("plant.delay", p.delay_samples, err) && ps.get_int("plant.substeps", p.substeps, err) &&
      ps.get("plant.coulomb", p.friction.coulomb, err) &&
      ps.get("plant.breakaway", p.friction.breakaway, err) &&
      ps.get("plant.cogging", p.disturbance.cogging_amplitude, err) &&
      ps.get("plant.cogging_pitch", p.disturbance.cogging_pitch, err) &&
      ps.get("plant.ripple", p.disturbance.ripple, err) &&
      ps.get("plant.random_force", p.disturbance.random_std, err) &&
      ps.get("plant.encoder_um", enc_um, err) && ps.get("ctrl.kp", s.kp, err) &&
      ps.get("ilc.k_ratio", s.ilc_k_ratio, err) && ps.get_int("ilc.cycles", s.ilc_cycles, err) &&
      ps.get_int("ilc.sections", s.ilc_sections, err) && ps.get_int("ilc.warm_cycles", warm, err) &&
      host::FieldKeys<ptp::IlcParams>("ilc", {"k", "sample_rate_hz", "cycle_samples"})
          .read_into(ps, s.ilc, err) &&
      host::FieldKeys<ptp::SlidingModeParams>("smc").read_into(ps, s.smc, err) &&
      ps.get("fir.ridge", s.fir_ridge, err) && ps.get("fir.tail_corner", s.tail_corner, err) &&
      ps.get_int("run.seeds", s.seeds, err) && ps.get("move.distance_mm", dist_mm, err) &&
      ps.get("move.duration_ms", dur_ms, err) && ps.get("move.pre_roll_ms", pre_ms, err) &&
      ps.get("ilc.cycle_ms", cycle_ms, err) && ps.get("ripple.pitch_mm", ripple_mm, err) &&
      ps.get_int("ripple.places", s.ripple_places, err) && ps.get("friction.move_mm", fr_mm, err) &&
      ps.get("friction.move_ms", fr_ms, err) && ps.get("friction.band_mm_s", fr_band, err);
  if (!ok) return false;
  if (warm < 0 || warm > 1000) {
    err = "ilc.warm_cycles must be in [0, 1000] (0: a cold start)";
    return false;
  }
  s.ilc_warm_cycles = static_cast<unsigned>(warm);
  s.friction_move_m = fr_mm * 1e-3;
  s.friction_move_s = fr_ms * 1e-3;
  s.friction_band_m_s = fr_band * 1e-3;
  p.encoder.resolution = enc_um * 1e-6;
  s.distance = dist_mm * 1e-3;
  s.duration = dur_ms * 1e-3;
  s.pre_roll_s = pre_ms * 1e-3;
  s.cycle_s = cycle_ms * 1e-3;
  s.ripple_pitch_m = ripple_mm * 1e-3;
  if (const auto st = p.validate(); ptp::is_error(st)) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.4g", (p.kv + p.damping) / p.mass);
    err = st == ptp::Status::out_of_range
              ? "the plant cannot be simulated: (plant.kv + plant.damping) / plant.mass = " +
                    std::string(rate) +
                    " 1/s is not resolved by one integration substep: check plant.mass and plant.kv, or "
                    "raise plant.substeps"
              : std::string("plant parameters rejected: ") + ptp::to_string(st);
    return false;
  }
  if (s.ilc_cycles < 1 || s.seeds < 1 || !(s.kp > 0) || !(s.ilc_k_ratio > 0) || s.ilc_sections < 1 ||
      s.ilc_sections > 2 || !(s.pre_roll_s >= 0) || !(s.cycle_s > 0)) {
    err =
        "controller parameters out of range (ilc.cycles >= 1, run.seeds >= 1, ctrl.kp > 0, ilc.k_ratio > 0, "
        "ilc.sections 1 or 2, move.pre_roll_ms >= 0, ilc.cycle_ms > 0)";
    return false;
  }
  if (!(s.ripple_pitch_m >= 0.0 && s.ripple_pitch_m <= 1.0) || s.ripple_places < 2 || s.ripple_places > 16) {
    err = "ripple.pitch_mm must be in [0, 1000] (0: no ripple feedforward) and ripple.places in [2, 16]";
    return false;
  }
  if (!(s.friction_move_m >= 0.0 && s.friction_move_m <= 0.015) || !(s.friction_move_s >= 0.005) ||
      !(s.friction_band_m_s > 0.0 && s.friction_band_m_s <= 1.0)) {
    err =
        "friction.move_mm must be in [0, 15] (0: no friction feedforward), friction.move_ms >= 5 and "
        "friction.band_mm_s in (0, 1000]";
    return false;
  }
  if (s.has_friction_term() && std::fabs(s.friction_move_s / s.friction_move_m - s.duration / s.distance) <
                                   0.1 * s.duration / s.distance) {
    err =
        "friction.move_mm / friction.move_ms must be a move of another speed than move.distance_mm / "
        "move.duration_ms (10 % apart at least): the friction term is what does not grow with the speed";
    return false;
  }
  if (s.distance < 0 || s.distance > 0.015 || !(s.duration >= 0.005)) {
    err = "move.distance_mm must be in [0, 15] and move.duration_ms >= 5 (counts must fit Q15.16)";
    return false;
  }
  return check_timing(ps, s, err);
}

int usage(int rc) {
  std::printf(
      "usage: ptp_paper1 [--config FILE] [--set key=value]... [--csv DIR] [--json FILE] [--quick] [--sweep]\n"
      "                  [--offsets]\n"
      "  --config FILE   key = value lines (see docs/paper1.md, 'Parameters')\n"
      "  --set k=v       one parameter (after --config; may repeat)\n"
      "  --csv DIR       write CSV traces into DIR (plots: tools/plot_paper1.py DIR)\n"
      "  --json FILE     write the JSON summary\n"
      "  --quick         one noise seed instead of five (faster, less strict)\n"
      "  --sweep         the design procedure on variants of the stage (mass, friction): one robustness\n"
      "                  table (and sweep1.csv + a plot with --csv)\n"
      "  --offsets       P + ILC at places of the travel (0 .. +-1 m, the int32 wrap of the count), each\n"
      "                  scalar: the same figures as at the origin (docs/blocks.md, 'Positions')\n");
  return rc;
}

/// ILC design from the stage FRF (eqs. 9-12): the bands and the exact per-cycle factor.
void print_ilc_design(const Setup& s) {
  namespace dz = ptp::design;
  const std::vector<dz::FrfPoint> frf = stage_frf(s.plant);  // G in counts per U (controller units)
  const double kp = s.kp_units();
  double f_unity = NAN;
  for (const auto& g : frf)
    if (kp * g.magnitude < 1.0) {
      f_unity = g.freq_hz;
      break;
    }
  const dz::IlcChoice chosen = design_ilc(s, frf);
  struct Design {
    const char* name;
    double k, tau_s, fc;
    std::size_t sections;
  } designs[] = {{"paper gains", 0.25 * kp, 0.004, 50.0, 1},
                 {"ours", s.ilc_k_ratio * kp, static_cast<double>(s.ilc.tau_samples) * s.period_s(),
                  s.ilc.cutoff_hz, s.ilc_sections},
                 {"from the FRF", chosen.k, static_cast<double>(chosen.tau_samples) * s.period_s(),
                  chosen.cutoff_hz, chosen.sections}};
  std::printf(
      "\nILC design on the stage FRF (eqs. 9-12): Kp|G| = 1 at %.1f Hz, so eq. 10 (Kp|G| >> 1) is not the "
      "limit\n",
      f_unity);
  std::printf("  %-12s %6s %6s | %10s %10s | %12s %12s | %s\n", "", "k/Kp", "tau ms", "eq.10 band",
              "eq.9 band", "|G^| @1 Hz", "eq.11 k/Kp", "worst |F| with the band");
  for (const auto& d : designs) {
    double worst = 0, f_worst = 0;
    for (const auto& g : frf) {
      const double F =
          dz::ilc_factor_filtered(g, kp, d.k, d.tau_s, dz::zero_phase_gain(g.freq_hz, d.fc, d.sections));
      if (F > worst) {
        worst = F;
        f_worst = g.freq_hz;
      }
    }
    std::printf(
        "  %-12s %6.2f %6.1f | %7.1f Hz %7.1f Hz | %12.3f %12.2f | %.3f at %.1f Hz (%.0f Hz band, %zu "
        "sect.)\n",
        d.name, d.k / kp, d.tau_s * 1e3, dz::learning_band_model_free(kp, d.k, d.tau_s),
        dz::learning_band_exact(frf, kp, d.k, d.tau_s), dz::ilc_factor(frf[1], kp, d.k, d.tau_s),
        dz::optimal_learning_gain(frf[1], kp, d.tau_s) / kp, worst, f_worst, d.fc, d.sections);
  }
  std::printf(
      "  from the FRF: choose_ilc (%s, %zu candidates with |F| <= 1.0025): the P-only error of the move "
      "predicted "
      "%.0f um,\n  after 10 cycles %.1f um during the move and %.1f um from 3 ms after it (linear model, no "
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

struct IlcTables {
  IlcResult<double> ours, paper_ilc;
  double ring{0};
};
/// P only (cycle 1) against the paper, then P + ILC per cycle with our gains and the paper's.
IlcTables print_p_only_and_ilc(const Setup& s) {
  const auto ours = run_ilc<double>(s, {1, 10, 40});
  Setup sp = s;
  sp.ilc_k_ratio = 0.25;
  sp.ilc.tau_samples = static_cast<std::uint32_t>(s.samples(0.004));  // 4 ms
  sp.ilc.cutoff_hz = 50.0;
  const auto paper_ilc = run_ilc<double>(sp);
  const Trace& p_only = ours.kept.front();
  const Metrics& m1 = ours.cycles.front();
  const double move_end = s.pre_roll_s + s.duration;
  const double ring = ringing_period_ms(p_only, move_end);
  std::printf("\nP only (cycle 1)                 paper    ours\n");
  std::printf("  lag at half stroke [ms]       %6.1f  %6.2f\n", 4.5, ours.lag_ms);
  std::printf("  max tracking error [um]       %6.0f  %6.1f\n", 1000.0, m1.max_err_um);
  std::printf("  overshoot [um]                %6.0f  %6.1f\n", 65.0, m1.overshoot_um);
  std::printf("  ringing period [ms]           %6.0f  %6.1f\n", 14.0, ring);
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
  {
    // what this run shows, not what the nominal stage showed: the last cycle against the best one
    std::size_t best = 0;
    for (std::size_t c = 1; c < ours.cycles.size(); ++c)
      if (ours.cycles[c].max_err_um < ours.cycles[best].max_err_um) best = c;
    const double last = ours.cycles.back().max_err_um, low = ours.cycles[best].max_err_um;
    const bool grows = last > 2.0 * low && last > low + 1.0;
    std::printf(
        "  growth (ours, %zu cycles): %s: cycle %zu %.1f um max error, the lowest %.1f um at cycle %zu%s\n",
        ours.cycles.size(), grows ? "GROWS" : "none", ours.cycles.size(), last, low, best + 1,
        grows ? " (learning diverges on this stage: lower k)" : "");
    if (ours.frozen_at > 0)
      std::printf(
          "  divergence guard (ilc.divergence_cycles %u, peak error 4x above the least): TRIPPED at cycle %d:"
          " learning frozen, v^ kept (the cycles after it run on the frozen v^)\n",
          static_cast<unsigned>(s.ilc.divergence_cycles), ours.frozen_at);
    else
      std::printf("  divergence guard (ilc.divergence_cycles %u): %s\n",
                  static_cast<unsigned>(s.ilc.divergence_cycles),
                  s.ilc.divergence_cycles > 0 ? "not tripped" : "off");
  }
  {
    // an extension: the FRF's design warm-started with what it learns on the FRF's linear model
    // (ours grows there, |F| 1.07 at 73.5 Hz: a warm start from it is refused as diverging)
    Setup warm = s;
    warm.ilc_warm_cycles = s.ilc_warm_cycles > 0 ? s.ilc_warm_cycles : 40;
    apply(warm, design_ilc(warm, stage_frf(warm.plant)));
    Setup cold = warm;
    cold.ilc_warm_cycles = 0;
    const auto w = run_ilc<double>(warm);
    std::printf(
        "  warm start (the FRF's design, v^ preloaded with what %u cycles learn on the stage's FRF, "
        "design::ilc_model_learned):\n  cycle 1 %.1f um over, %.0f ms, %.1f um max; targets first met at "
        "cycle %d (from v^ = 0: %d)\n",
        warm.ilc_warm_cycles, w.cycles[0].overshoot_um, w.cycles[0].settle_ms, w.cycles[0].max_err_um,
        first_meeting(w.cycles), first_meeting(run_ilc<double>(cold).cycles));
  }

  return {.ours = ours, .paper_ilc = paper_ilc, .ring = ring};
}

constexpr double kPaperSsd[7] = {425.7, 118.3, 20.4, 3.7, 3.0, 3.0, 4.1};  // Table 2, 1e5 U^2
struct Table2 {
  std::size_t k1{0}, kl{0};
  std::vector<double> xr_w, v_w, ssd_fit, ssd_eq16, ssd_held_out, n2s;
  int n2_held_out{0};  // the n2 of least held-out SSD
};
/// Table 2: FIR fits for n2 = 0..6 (paper structure, n1 = 3) to the learned signal.
Table2 print_table2(const Setup& s, const IlcResult<double>& ours) {
  // Remark 7 window: from the move start to (T_f + tau)/T after it.
  const auto win = remark7_window(s, s.duration);  // not a structured binding: the lambda below uses it
  const std::size_t k1 = win.first, kl = win.second;
  // the held-out move: the ILC learns it too, and each fit to the base move is scored on it
  const auto held = run_held_out_ilc(s);
  const auto vwin = remark7_window(s, kHeldOutDuration);
  const std::size_t vk1 = vwin.first, vkl = vwin.second;
  std::vector<double> ssd_held(7);
  std::vector<double> xr_w(ours.xr_counts.begin(), ours.xr_counts.end()),
      v_w(ours.vhat_units.begin(), ours.vhat_units.end());
  std::vector<double> ssd_fit(7), ssd_eq16(7), n2s(7);
  const auto sweep_one = [&]<std::size_t N2>(std::integral_constant<std::size_t, N2>) {
    ssd_fit[N2] = fit_position_fir_window<3, N2>(xr_w, v_w, k1, kl, false).ssd / 1e5;
    const auto f16 = fit_position_fir_window<3, N2>(xr_w, v_w, k1, kl, true);
    ssd_eq16[N2] = f16.ssd / 1e5;
    ssd_held[N2] = position_fir_ssd(f16.coeffs, 3, held.xr_counts, held.vhat_units, vk1, vkl) / 1e5;
    n2s[N2] = static_cast<double>(N2);
  };
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (sweep_one(std::integral_constant<std::size_t, I>{}), ...);
  }
  (std::make_index_sequence<7>{});
  std::printf(
      "\nTable 2: SSD between the ILC signal and the FIR (n1 = 3), 1e5 U^2, over the Remark 7 window (%zu "
      "samples)\n",
      kl - k1 + 1);
  std::printf("  n2            ");
  for (int i = 0; i < 7; ++i) std::printf("%8d", i);
  std::printf("\n  paper         ");
  for (double v : kPaperSsd) std::printf("%8.1f", v);
  std::printf("\n  ours (eq. 15) ");
  for (double v : ssd_fit) std::printf("%8.1f", v);
  std::printf("\n  ours + eq. 16 ");
  for (double v : ssd_eq16) std::printf("%8.1f", v);
  std::printf("\n  held out      ");
  for (double v : ssd_held) std::printf("%8.1f", v);
  const int n2_held = static_cast<int>(std::min_element(ssd_held.begin(), ssd_held.end()) - ssd_held.begin());
  std::printf(
      "\n  held out: the eq. 16 fit to the base move scored on the learned signal of a %.0f mm / %.0f ms "
      "move "
      "(not\n  a case; its Remark 7 window, %zu samples): least at n2 = %d\n",
      kHeldOutDistance * 1e3, kHeldOutDuration * 1e3, vkl - vk1 + 1, n2_held);

  return {.k1 = k1,
          .kl = kl,
          .xr_w = xr_w,
          .v_w = v_w,
          .ssd_fit = ssd_fit,
          .ssd_eq16 = ssd_eq16,
          .ssd_held_out = ssd_held,
          .n2s = n2s,
          .n2_held_out = n2_held};
}

struct FirCases {
  Setup ours_setup;  // the setup with our loop's ripple table
  RippleResult ripple;
  FirFit fit_paper, fit_ours;
  Moves base, c2;
  CaseResult base_ours, base_paper, r1, r2, r3a, r3b, p1, p3b;
  ImpactResult r4;
};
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

/// P + FIR + SMC trained once on the base move: the base move and the paper's cases 1-4.
FirCases print_fir_smc(const Setup& s, const IlcResult<double>& ours, const Table2& t) {
  const auto& [k1, kl, xr_w, v_w, ssd_fit_unused, ssd_eq16_unused, held_unused, n2s_unused, n2h_unused] = t;
  const auto fit_paper = fit_position_fir_window<3, 4>(xr_w, v_w, k1, kl, true);
  const auto fit_ours = fit_ours_fir(s, ours);
  const RippleResult ripple = fit_ripple(s, ours, fit_ours);
  const Setup so = with_ripple(s, ripple);  // our loop with the ripple table
  std::printf(
      "\nFIR fits: paper structure n1 3, n2 4, eq. 16 -> %s, sum w^ = %.2e; ours on increments n1 10, n2 8 + "
      "one-pole tail at %.0f rad/s, ridge %.0e -> %s\n",
      ptp::to_string(fit_paper.status),
      [&] {
        double a = 0;
        for (double c : fit_paper.coeffs) a += c;
        return a;
      }(),
      s.tail_corner, s.fir_ridge, ptp::to_string(fit_ours.status));
  // our structure's n1 and n2 against a move the fit did not see: the fit's own SSD
  // falls with every tap, the held-out one has its least where the structure generalises
  {
    const auto held = run_held_out_ilc(s);
    std::printf(
        "  ours, n1/n2: SSD on the fitted cycle / on the held-out %.0f mm / %.0f ms move's (1e5 U^2)\n   ",
        kHeldOutDistance * 1e3, kHeldOutDuration * 1e3);
    const auto one = [&]<std::size_t N1, std::size_t N2>(std::index_sequence<N1, N2>) {
      const auto f =
          fit_increment_fir<N1, N2, true>(ours.xr_counts, ours.vhat_units, s.fir_ridge, s.tail_pole());
      std::printf(
          "  %zu/%zu %.2f / %.2f", N1, N2, f.ssd / 1e5,
          increment_fir_ssd<N1, N2, true>(f.coeffs, s.tail_pole(), held.xr_counts, held.vhat_units) / 1e5);
    };
    one(std::index_sequence<3, 4>{});
    one(std::index_sequence<6, 6>{});
    one(std::index_sequence<10, 8>{});
    one(std::index_sequence<14, 10>{});
    one(std::index_sequence<20, 12>{});
    std::printf("\n");
  }
  std::printf("  w^ (paper structure):");
  for (double c : fit_paper.coeffs) std::printf(" %.4f", c);
  std::printf("\n");
  print_ripple(s, ripple);
  if (s.has_friction_term())
    std::printf(
        "  friction feedforward: fitted with our FIR on the base move and a %.0f mm / %.0f ms move (learned "
        "40 "
        "cycles), sign full from %.1f mm/s -> gain %.1f U (the plant's F_c / kv: %.1f U)\n",
        s.friction_move_m * 1e3, s.friction_move_s * 1e3, s.friction_band_m_s * 1e3, fit_ours.coeffs.back(),
        s.plant.friction.coulomb / s.plant.kv / kU);
  else
    std::printf("  friction feedforward: none (friction.move_mm = 0)\n");
  Setup plain_s = so;  // the same loop without the friction term (the FIR refitted to the base move alone)
  plain_s.friction_move_m = 0.0;
  const FirFit fit_plain = fit_ours_fir(plain_s, ours);
  const auto [base, c1, c2, c3a, c3b] = case_moves(s);
  const auto base_ours = run_case<double>(Config::ours, so, fit_ours.coeffs, base, 0.2);
  const auto base_paper = run_case<double>(Config::paper, s, fit_paper.coeffs, base, 0.2);
  const auto r1 = run_case<double>(Config::ours, so, fit_ours.coeffs, c1, 0.25);
  const auto r2 = run_case<double>(Config::ours, so, fit_ours.coeffs, c2, 0.4);
  const auto r3a = run_case<double>(Config::ours, so, fit_ours.coeffs, c3a, 0.7);
  const auto r3b = run_case<double>(Config::ours, so, fit_ours.coeffs, c3b, 0.7);
  const auto r3b_plain = run_case<double>(Config::ours, with_ripple(s, {}), fit_ours.coeffs, c3b, 0.7);
  const auto r1_plain = run_case<double>(Config::ours, plain_s, fit_plain.coeffs, c1, 0.25);
  const auto r4 = run_impact<double>(Config::ours, so, fit_ours.coeffs, base, 0.3, 0.12);
  const auto p1 = run_case<double>(Config::paper, s, fit_paper.coeffs, c1, 0.25);
  const auto p3b = run_case<double>(Config::paper, s, fit_paper.coeffs, c3b, 0.7);

  print_header(
      "P + FIR + SMC, trained once on the base move (ours: and its friction term on a second move; worst "
      "over seeds and moves; t_s = 5 um-stabilised time)");
  print_row("base, paper structure (7 taps)", {12, 2, NAN}, base_paper.m);
  print_row("base, ours (18 taps + tail)", {12, 2, NAN}, base_ours.m);
  print_row("case 1: 8 mm / 25 ms (7.5 g)", {43.5, 5, NAN}, r1.m);
  print_row("case 1, no friction term", {43.5, 5, NAN}, r1_plain.m);
  print_row("case 1, paper structure", {43.5, 5, NAN}, p1.m);
  print_row("case 2: +2 mm then to -2 mm", {10.5, 1, NAN}, r2.m);
  print_row("case 3a: reciprocating 6 x 2 mm", {10.5, 3, NAN}, r3a.m);
  print_row("case 3b: stair 6 x 2 mm", {15, 8, NAN}, r3b.m);
  print_row("case 3b, no ripple table", {15, 8, NAN}, r3b_plain.m);
  print_row("case 3b, paper structure", {15, 8, NAN}, p3b.m);
  print_row("case 4: hammer (t_s = recovery)", {NAN, NAN, NAN}, r4.m);
  std::printf("  case 2 per move (paper: 4.5 um / ~0 ms forward, 10.5 um / 1 ms back):");
  for (std::size_t i = 0; i < c2.size(); ++i) {
    const auto m = segment_metrics(r2.trace, c2, i, 0.4);
    std::printf("  move %zu: %.1f um / %.0f ms", i + 1, m.overshoot_um, m.settle_ms);
  }
  std::printf("\n");

  return {.ours_setup = so,
          .ripple = ripple,
          .fit_paper = fit_paper,
          .fit_ours = fit_ours,
          .base = base,
          .c2 = c2,
          .base_ours = base_ours,
          .base_paper = base_paper,
          .r1 = r1,
          .r2 = r2,
          .r3a = r3a,
          .r3b = r3b,
          .p1 = p1,
          .p3b = p3b,
          .r4 = r4};
}

struct ScalarRuns {
  IlcResult<double> ilc_d;
  IlcResult<float> ilc_f;
  IlcResult<Q16> ilc_q;
  CaseResult fir_f, fir_q;
};
/// float and fixed point: the same loops as double.
ScalarRuns print_scalar_types(const Setup& s, const FirCases& f) {
  const auto& fit_ours = f.fit_ours;
  const auto& base = f.base;
  const auto& base_ours = f.base_ours;
  Setup sq = s;
  sq.ilc_cycles = 10;
  const auto ilc_d = run_ilc<double>(sq);
  const auto ilc_f = run_ilc<float>(sq);
  const auto ilc_q = run_ilc<Q16>(sq);
  const auto fir_f = run_case<float>(Config::ours, f.ours_setup, fit_ours.coeffs, base, 0.2);
  const auto fir_q = run_case<Q16>(Config::ours, f.ours_setup, fit_ours.coeffs, base, 0.2);
  std::printf("\nScalar types (ILC cycle 10 | P + FIR + SMC base move): over um, t_s ms, max um\n");
  const auto pr = [](const char* n, const Metrics& a, const Metrics& b) {
    std::printf("  %-22s %7.1f %6.1f %7.1f | %7.1f %6.1f %7.1f\n", n, a.overshoot_um, a.settle_ms,
                a.max_err_um, b.overshoot_um, b.settle_ms, b.max_err_um);
  };
  pr("double", ilc_d.cycles.back(), base_ours.m);
  pr("float", ilc_f.cycles.back(), fir_f.m);
  pr("fixed Q15.16 (int32)", ilc_q.cycles.back(), fir_q.m);

  return {.ilc_d = ilc_d, .ilc_f = ilc_f, .ilc_q = ilc_q, .fir_f = fir_f, .fir_q = fir_q};
}

/// CSV traces and tables for the plots (tools/plot_paper1.py), and the PNGs when matplotlib is there.
void write_csv(const std::string& csv_dir, const IlcTables& il, const Table2& tb, const FirCases& f) {
  const std::filesystem::path dir = csv_dir;
  const auto& [ours, paper_ilc, ring] = il;
  const Trace& p_only = ours.kept.front();
  const auto& [k1, kl, xr_w, v_w, ssd_fit, ssd_eq16, ssd_held_out, n2s, n2_held_out] = tb;
  const auto& [ours_setup, ripple, fit_paper, fit_ours, base, c2, base_ours, base_paper, r1, r2, r3a, r3b, p1,
               p3b, r4] = f;
  write_trace(dir, "p_only", p_only);
  write_trace(dir, "ilc_cycle10", ours.kept[1]);
  write_trace(dir, "ilc_cycle40", ours.kept[2]);
  write_trace(dir, "fir_smc_base", base_ours.trace);
  write_trace(dir, "fir_smc_base_paper", base_paper.trace);
  write_trace(dir, "case1", r1.trace);
  write_trace(dir, "case2", r2.trace);
  write_trace(dir, "case3a", r3a.trace);
  write_trace(dir, "case3b", r3b.trace);
  write_trace(dir, "case4", r4.trace);
  std::vector<double> cyc, o1, t1, e1, o2, t2, e2;
  for (std::size_t c = 0; c < ours.cycles.size(); ++c) {
    cyc.push_back(static_cast<double>(c + 1));
    o1.push_back(ours.cycles[c].overshoot_um);
    t1.push_back(ours.cycles[c].settle_ms);
    e1.push_back(ours.cycles[c].max_err_um);
    const auto& b = paper_ilc.cycles[std::min(c, paper_ilc.cycles.size() - 1)];
    o2.push_back(b.overshoot_um);
    t2.push_back(b.settle_ms);
    e2.push_back(b.max_err_um);
  }
  host::Csv()
      .col("cycle", cyc)
      .col("ours_over_um", o1)
      .col("ours_settle_ms", t1)
      .col("ours_max_um", e1)
      .col("paper_gains_over_um", o2)
      .col("paper_gains_settle_ms", t2)
      .col("paper_gains_max_um", e2)
      .write(dir / "ilc_cycles.csv");
  std::vector<double> pssd(kPaperSsd, kPaperSsd + 7);
  host::Csv()
      .col("n2", n2s)
      .col("paper", pssd)
      .col("ours_eq15", ssd_fit)
      .col("ours_eq16", ssd_eq16)
      .col("ours_held_out", ssd_held_out)
      .write(dir / "fir_sweep.csv");
  // Fig. 6(a): the ILC signal and the FIR outputs for n2 = 0 and 4
  std::vector<double> t, v, f0, f4;
  const auto f0c = fit_position_fir_window<3, 0>(xr_w, v_w, k1, kl, true).coeffs;
  for (std::size_t k = 0; k < ours.vhat_units.size(); ++k) {
    t.push_back(static_cast<double>(k) * p_only.period);
    v.push_back(ours.vhat_units[k]);
    double a = 0, b = 0;
    for (std::size_t i = 0; i < 3; ++i)
      a += f0c[i] * xr_at(xr_w, static_cast<long>(k) - 2 + static_cast<long>(i));
    for (std::size_t i = 0; i < 7; ++i)
      b += fit_paper.coeffs[i] * xr_at(xr_w, static_cast<long>(k) - 2 + static_cast<long>(i));
    f0.push_back(a);
    f4.push_back(b);
  }
  host::Csv()
      .col("t_s", t)
      .col("ilc_U", v)
      .col("fir_n2_0_U", f0)
      .col("fir_n2_4_U", f4)
      .write(dir / "fir_signals.csv");
  std::printf("\nCSV traces written to %s\n", csv_dir.c_str());
  // PNG plots: Debian's python3 with matplotlib, when present (the library itself needs neither)
  host::run_plot_script("ptp_paper1", PTP_SOURCE_DIR, "plot_paper1.py", csv_dir);
}

/// The JSON summary (docs/paper1_results.md shows it).
void write_json(const std::string& json_file, const Setup& s, const IlcTables& il, const Table2& t,
                const FirCases& f, const ScalarRuns& sr) {
  const auto& [ours, paper_ilc, ring] = il;
  const Metrics& m1 = ours.cycles.front();
  const auto& [k1, kl, xr_w, v_w, ssd_fit, ssd_eq16, ssd_held_out, n2s, n2_held_out] = t;
  const auto& [ours_setup, ripple, fit_paper, fit_ours, base, c2, base_ours, base_paper, r1, r2, r3a, r3b, p1,
               p3b, r4] = f;
  const auto& [ilc_d, ilc_f, ilc_q, fir_f, fir_q] = sr;
  host::Json j;
  j.begin_object();
  j.begin_object("p_only")
      .num("overshoot_um", m1.overshoot_um)
      .num("settle_ms", m1.settle_ms)
      .num("max_err_um", m1.max_err_um)
      .num("lag_ms", ours.lag_ms)
      .num("ringing_period_ms", ring)
      .num("steady_um", m1.steady_um)
      .end_object();
  for (const auto& [key, cycles] :
       {std::pair{"ilc", &ours.cycles}, std::pair{"ilc_paper_gains", &paper_ilc.cycles}}) {
    j.begin_array(key);
    for (std::size_t c = 0; c < cycles->size(); ++c)
      j.begin_object()
          .num("cycle", static_cast<double>(c + 1))
          .num("overshoot_um", (*cycles)[c].overshoot_um)
          .num("settle_ms", (*cycles)[c].settle_ms)
          .num("max_err_um", (*cycles)[c].max_err_um)
          .end_object();
    j.end_array();
  }
  j.begin_array("fir_sweep");
  for (int i = 0; i < 7; ++i)
    j.begin_object()
        .num("n2", i)
        .num("ssd", ssd_fit[static_cast<std::size_t>(i)] * 1e5)
        .num("ssd_eq16", ssd_eq16[static_cast<std::size_t>(i)] * 1e5)
        .num("ssd_held_out", ssd_held_out[static_cast<std::size_t>(i)] * 1e5)
        .num("paper_ssd", kPaperSsd[i] * 1e5)
        .end_object();
  j.end_array();
  json_metrics(j, "fir_smc", base_ours.m);
  json_metrics(j, "fir_smc_paper", base_paper.m);
  j.begin_object("cases");
  json_metrics(j, "1", r1.m);
  json_metrics(j, "2", r2.m);
  json_metrics(j, "3a", r3a.m);
  json_metrics(j, "3b", r3b.m);
  json_metrics(j, "4", r4.m);
  j.end_object();
  j.begin_object("scalar_types");
  json_metrics(j, "ilc10_double", ilc_d.cycles.back());
  json_metrics(j, "ilc10_float", ilc_f.cycles.back());
  json_metrics(j, "ilc10_q15_16", ilc_q.cycles.back());
  json_metrics(j, "fir_smc_float", fir_f.m);
  json_metrics(j, "fir_smc_q15_16", fir_q.m);
  j.end_object();
  j.num("seeds", s.seeds);
  j.end_object();
  host::write_or_exit("ptp_paper1", json_file, j.text());
  std::printf("JSON summary written to %s\n", json_file.c_str());
}

// --- --sweep: the procedure on variants of the stage ---------------------------------------------
struct Variant {
  const char* name;
  double mass{1}, friction{1};  // factors on the machine's mass and on Coulomb and breakaway
  double rate_hz{0};            // another loop rate (0: the machine's)
};
struct SweepRow {
  std::string name;
  ptp::design::IlcChoice ilc;
  int first_designed{-1}, first_fixed{-1};  // the cycle meeting the ILC targets (warm-started, fixed design)
  int first_cold{-1};                       // ... the designed ILC from a cold start (v^ = 0)
  int frozen_at{0};  // the cycle at which the designed ILC's divergence guard froze learning; 0 = never
  Metrics c10;       // cycle 10 of the designed ILC
  std::array<Metrics, 5> cases{};  // base, 1, 2, 3a, 3b with P + FIR + SMC
  ptp::SlidingModeParams smc{};    // the SMC the check in motion kept
  int nominal_smc_fails{0};        // cases failing with the nominal SMC
  std::vector<std::string> fails;
  double period_s{kT};  // the variant's loop period
  double kp{0};         // 1/s, the Kp the procedure kept
  bool smc_adapted{false};
  double seconds{0};
};
constexpr std::array<const char*, 5> kCaseNames{"base", "case 1", "case 2", "case 3a", "case 3b"};
constexpr double kKpLowered = 0.75;  // the check's second Kp, a factor on the machine's
// the procedure's warm start: the ILC learns this many cycles on the FRF's model first
// (design::ilc_model_learned) unless ilc.warm_cycles gives another count
constexpr unsigned kSweepWarmCycles = 40;
constexpr int kProcedureCycles = 40;  // the cycles the procedure learns on the stage

/// The procedure on one setup: the ILC designed from its FRF, learned for 40 cycles, our FIR fitted
/// to what it learned, the ripple table fitted from the base move learned at the setup's places
/// (a failed fit is a failure), and P + FIR + SMC on the base move and cases 1-3b (the check in motion,
/// which adapts the SMC). Fails against the procedure's goals: ILC targets by cycle 10; every case
/// within 12 um overshoot and 5 ms 5 um-settling.
SweepRow design_and_check(Setup s, SweepRow row, const ptp::design::IlcChoice& design) {
  row.kp = s.kp;
  row.ilc = design;
  if (ptp::is_error(row.ilc.status)) {
    row.fails.push_back(std::string("ILC design: ") + ptp::to_string(row.ilc.status));
    return row;
  }
  apply(s, row.ilc);
  const auto ilc = run_ilc<double>(s);
  row.first_designed = first_meeting(ilc.cycles);
  {
    Setup cold = s;
    cold.ilc_warm_cycles = 0;
    row.first_cold = first_meeting(run_ilc<double>(cold).cycles);
  }
  row.c10 = ilc.cycles[9];
  if (row.first_designed < 0 || row.first_designed > 10)
    row.fails.push_back("ILC targets not met by cycle 10");
  row.frozen_at = ilc.frozen_at;
  if (row.frozen_at > 0)
    row.fails.push_back("ILC divergence guard tripped at cycle " + std::to_string(row.frozen_at));
  const FirFit fit = fit_ours_fir(s, ilc);
  if (ptp::is_error(fit.status)) {
    row.fails.push_back(std::string("FIR fit: ") + ptp::to_string(fit.status));
    return row;
  }
  const RippleResult ripple = fit_ripple(s, ilc, fit);
  if (s.ripple_pitch_m > 0.0 && ptp::is_error(ripple.status))
    row.fails.push_back(std::string("ripple fit: ") + ptp::to_string(ripple.status));
  const MotionCheck mc = check_in_motion(with_ripple(s, ripple), fit.coeffs);
  row.cases = mc.cases;
  row.smc = mc.smc;
  row.nominal_smc_fails = mc.nominal_fails;
  row.smc_adapted = mc.smc.f_max != s.smc.f_max || mc.smc.delta != s.smc.delta;
  for (std::size_t i = 0; i < row.cases.size(); ++i)
    if (check_fails(row.cases[i]))
      row.fails.push_back(std::string(kCaseNames[i]) + ": beyond 12 um or 5 ms" +
                          (row.cases[i].overshoot_um > kCheckOvershootUm ? " (overshoot" : " (settling") +
                          ", Kp " + std::to_string(static_cast<int>(row.kp)) + ", SMC f_max " +
                          std::to_string(static_cast<int>(row.smc.f_max)) + " U, delta " +
                          std::to_string(static_cast<int>(row.smc.delta)) + " counts)");
  return row;
}

/// One variant: the procedure with the machine's Kp and, when anything fails, again with Kp
/// lowered by a quarter (a design step to redo: the lighter table settles by stick-slip with
/// the nominal Kp, and a larger Kp is worse on every variant at 1 kHz, docs/paper1.md). At each
/// Kp the ILC design with the better predicted error goes first, then the best design with the
/// other band order (one or two sections): the prediction has no friction, and the FIR fitted to
/// what each learned generalises differently to the cases. The first candidate that passes
/// everything ends the search; otherwise the fewer failures win, then the smaller excess of the
/// cases over the limits, then the earlier candidate.
SweepRow sweep_one(const Setup& nominal, const Variant& v) {
  SweepRow row;
  row.name = v.name;
  Setup s = nominal;
  s.plant.mass *= v.mass;
  s.plant.friction.coulomb *= v.friction;
  s.plant.friction.breakaway *= v.friction;
  if (v.rate_hz > 0) s.set_period(1.0 / v.rate_hz);
  row.period_s = s.period_s();
  s.ilc_cycles = kProcedureCycles;
  {
    Setup fixed = s;  // the nominal stage's design, from a cold start
    fixed.ilc_warm_cycles = 0;
    row.first_fixed = first_meeting(run_ilc<double>(fixed).cycles);
  }
  if (s.ilc_warm_cycles == 0) s.ilc_warm_cycles = kSweepWarmCycles;  // the procedure warm-starts the ILC
  const auto frf = stage_frf(s.plant);
  const auto key = [](const SweepRow& r) { return std::pair{r.fails.size(), check_score(r.cases).second}; };
  std::optional<SweepRow> best;
  for (const double kp : {s.kp, kKpLowered * s.kp}) {
    Setup sk = s;
    sk.kp = kp;
    std::array<ptp::design::IlcChoice, 2> designs{};
    for (std::size_t n = 1; n <= 2; ++n)
      designs[n - 1] = design_ilc(sk, frf, {.min_sections = n, .max_sections = n});
    if (ptp::is_usable(designs[1].status) &&
        (!ptp::is_usable(designs[0].status) || designs[1].score < designs[0].score))
      std::swap(designs[0], designs[1]);
    for (const auto& d : designs) {
      SweepRow r = design_and_check(sk, row, d);
      if (!best || key(r) < key(*best)) best = std::move(r);
      if (best->fails.empty()) return *best;
    }
  }
  return *best;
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
  std::printf(
      "ptp_paper1 --sweep: the ILC designed from each variant's FRF (choose_ilc), warm-started from it, "
      "learned 40 "
      "cycles,\n  our FIR and friction term fitted to it, the ripple table fitted on the base move learned "
      "at %d places over the %.0f mm "
      "pitch, P + "
      "FIR + SMC\n  on the base move and cases 1-3b (%d noise seed(s), worst reported)\n",
      s.ripple_places, s.ripple_pitch_m * 1e3, s.seeds);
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
IlcResult<T> ilc_at(Setup s, std::int64_t origin_counts, double physical_m) {
  s.ilc_cycles = 10;
  s.origin_counts = origin_counts;
  return run_ilc<T>(s, {}, physical_m);
}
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
    if (f.rfind("ILC", 0) != 0 && f.find("beyond 12 um") == std::string::npos) {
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
  bool sweep = false, offsets = false;
  const int rc = host::parse_demo_args(
      "ptp_paper1", argc, argv, args,
      [&](const std::string& a, auto, std::string&) {
        if (a == "--offsets") return offsets = true;
        if (a != "--sweep") return false;
        sweep = true;
        return true;
      },
      [] { (void)usage(0); });
  if (rc >= 0) return rc;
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

  print_ilc_design(s);
  const IlcTables il = print_p_only_and_ilc(s);
  const Table2 t = print_table2(s, il.ours);
  const FirCases f = print_fir_smc(s, il.ours, t);
  const ScalarRuns sr = print_scalar_types(s, f);
  if (!csv_dir.empty()) write_csv(csv_dir, il, t, f);
  if (!json_file.empty()) write_json(json_file, s, il, t, f, sr);
  // one verdict per run: 0 pass, 1 a criterion missed, 2 bad input
  return print_verdict(s) == 0 ? 0 : 1;
}
