// SPDX-License-Identifier: MIT
// Paper 1's experiments as computations (ptp_paper1 prints them; nothing here prints): the ILC
// design on the stage's FRF, P only and P + ILC per cycle, Table 2's FIR fits, P + FIR + SMC on the
// base move and the robustness cases 1-4, and the same loops in float and fixed point.
#pragma once

#include <ptp/design/ilc_design.hpp>
#include <ptp/sim/frf.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "scenario.hpp"

namespace paper1 {

/// The period of the first ringing after `after` (s), from the first two peaks above the reference.
inline double ringing_period_ms(const Trace& tr, double after) {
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

// --- the ILC design on the stage's FRF (eqs. 9-12) ------------------------------------------------
struct IlcDesignRow {
  const char* name;
  double k, tau_s, fc;
  std::size_t sections;
  double band10, band9, factor_1hz, k11_ratio;  // eq. 10 and eq. 9 bands (Hz), |G^| and eq. 11 k at 1 Hz
  double worst, f_worst;                        // the worst |F| with the band, and where (Hz)
};
struct IlcDesign {
  double kp{0};
  double f_unity{NAN};  // where Kp|G| = 1
  ptp::design::IlcChoice chosen{};
  std::vector<IlcDesignRow> rows;  // the paper's gains, ours, and the FRF's choice
};
inline IlcDesign ilc_design(const Setup& s) {
  namespace dz = ptp::design;
  const std::vector<dz::FrfPoint> frf = stage_frf(s.plant);  // G in counts per U (controller units)
  IlcDesign d;
  d.kp = s.kp_units();
  const double kp = d.kp;
  for (const auto& g : frf)
    if (kp * g.magnitude < 1.0) {
      d.f_unity = g.freq_hz;
      break;
    }
  d.chosen = design_ilc(s, frf);
  const auto gains = [](const char* name, double k, double tau_s, double fc, std::size_t sections) {
    IlcDesignRow r{};
    r.name = name;
    r.k = k;
    r.tau_s = tau_s;
    r.fc = fc;
    r.sections = sections;
    return r;
  };
  d.rows = {gains("paper gains", 0.25 * kp, 0.004, 50.0, 1),
            gains("ours", s.ilc_k_ratio * kp, static_cast<double>(s.ilc.tau_samples) * s.period_s(),
                  s.ilc.cutoff_hz, s.ilc_sections)};
  if (ptp::is_usable(d.chosen.status))  // none for an unstable P loop
    d.rows.push_back(gains("from the FRF", d.chosen.k,
                           static_cast<double>(d.chosen.tau_samples) * s.period_s(), d.chosen.cutoff_hz,
                           d.chosen.sections));
  for (auto& r : d.rows) {
    r.worst = 0;
    r.f_worst = 0;
    for (const auto& g : frf) {
      const double F =
          dz::ilc_factor_filtered(g, kp, r.k, r.tau_s, dz::zero_phase_gain(g.freq_hz, r.fc, r.sections));
      if (F > r.worst) {
        r.worst = F;
        r.f_worst = g.freq_hz;
      }
    }
    r.band10 = dz::learning_band_model_free(kp, r.k, r.tau_s);
    r.band9 = dz::learning_band_exact(frf, kp, r.k, r.tau_s);
    r.factor_1hz = dz::ilc_factor(frf[1], kp, r.k, r.tau_s);
    r.k11_ratio = dz::optimal_learning_gain(frf[1], kp, r.tau_s) / kp;
  }
  return d;
}

// --- P only and P + ILC per cycle (Fig. 5) --------------------------------------------------------
struct IlcTables {
  IlcResult<double> ours, paper_ilc;
  double ring{0};
  std::size_t best{0};  // the cycle (from 0) of ours' least max error
  bool grows{false};    // ours' last cycle well above its best: learning diverges on this stage
  // an extension: the FRF's design warm-started with what it learns on the FRF's linear model
  unsigned warm_cycles{0};
  Metrics warm_cycle1{};
  int warm_first{-1}, cold_first{-1};
  ptp::Status warm_design{ptp::Status::ok};  // choose_ilc's status for the warm start's design
};
inline IlcTables ilc_tables(const Setup& s) {
  IlcTables r;
  r.ours = run_ilc<double>(s, {1, 10, 40});
  Setup sp = s;
  sp.ilc_k_ratio = 0.25;
  sp.ilc.tau_samples = static_cast<std::uint32_t>(s.samples(0.004));  // 4 ms
  sp.ilc.cutoff_hz = 50.0;
  r.paper_ilc = run_ilc<double>(sp);
  r.ring = ringing_period_ms(r.ours.kept.front(), s.pre_roll_s + s.duration);
  // what this run shows, not what the nominal stage showed: the last cycle against the best one
  const auto& c = r.ours.cycles;
  for (std::size_t k = 1; k < c.size(); ++k)
    if (c[k].max_err_um < c[r.best].max_err_um) r.best = k;
  const double last = c.back().max_err_um, low = c[r.best].max_err_um;
  r.grows = last > 2.0 * low && last > low + 1.0;
  // ours grows there, |F| 1.07 at 73.5 Hz: a warm start from it is refused as diverging
  Setup warm = s;
  warm.ilc_warm_cycles = s.ilc_warm_cycles > 0 ? s.ilc_warm_cycles : 40;
  const auto chosen = design_ilc(warm, design_frf(warm));
  r.warm_design = chosen.status;
  if (!ptp::is_usable(chosen.status)) return r;  // no design to warm-start (the P loop unstable)
  apply(warm, chosen);
  Setup cold = warm;
  cold.ilc_warm_cycles = 0;
  const auto w = run_ilc<double>(warm);
  r.warm_cycles = warm.ilc_warm_cycles;
  r.warm_cycle1 = w.cycles[0];
  r.warm_first = first_meeting(w.cycles);
  r.cold_first = first_meeting(run_ilc<double>(cold).cycles);
  return r;
}

// --- Table 2: FIR fits for n2 = 0..6 (paper structure, n1 = 3) to the learned signal ---------------
inline constexpr double kPaperSsd[7] = {425.7, 118.3, 20.4, 3.7, 3.0, 3.0, 4.1};  // Table 2, 1e5 U^2
struct Table2 {
  std::size_t k1{0}, kl{0};    // the Remark 7 window of the base move
  std::size_t held_window{0};  // the held-out move's window, samples
  std::vector<double> xr_w, v_w, ssd_fit, ssd_eq16, ssd_held_out, n2s;
  int n2_held_out{0};  // the n2 of least held-out SSD
};
inline Table2 table2(const Setup& s, const IlcResult<double>& ours) {
  Table2 t;
  // Remark 7 window: from the move start to (T_f + tau)/T after it.
  const auto win = remark7_window(s, s.duration);  // not a structured binding: the lambda below uses it
  t.k1 = win.first;
  t.kl = win.second;
  // the held-out move: the ILC learns it too, and each fit to the base move is scored on it
  const auto held = run_held_out_ilc(s);
  const auto vwin = remark7_window(s, kHeldOutDuration);
  const std::size_t vk1 = vwin.first, vkl = vwin.second;
  t.held_window = vkl - vk1 + 1;
  t.xr_w.assign(ours.xr_counts.begin(), ours.xr_counts.end());
  t.v_w.assign(ours.vhat_units.begin(), ours.vhat_units.end());
  t.ssd_fit.resize(7);
  t.ssd_eq16.resize(7);
  t.ssd_held_out.resize(7);
  t.n2s.resize(7);
  const auto sweep_one = [&]<std::size_t N2>(std::integral_constant<std::size_t, N2>) {
    t.ssd_fit[N2] = fit_position_fir_window<3, N2>(t.xr_w, t.v_w, t.k1, t.kl, false).ssd / 1e5;
    const auto f16 = fit_position_fir_window<3, N2>(t.xr_w, t.v_w, t.k1, t.kl, true);
    t.ssd_eq16[N2] = f16.ssd / 1e5;
    t.ssd_held_out[N2] = position_fir_ssd(f16.coeffs, 3, held.xr_counts, held.vhat_units, vk1, vkl) / 1e5;
    t.n2s[N2] = static_cast<double>(N2);
  };
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (sweep_one(std::integral_constant<std::size_t, I>{}), ...);
  }
  (std::make_index_sequence<7>{});
  t.n2_held_out = static_cast<int>(std::min_element(t.ssd_held_out.begin(), t.ssd_held_out.end()) -
                                   t.ssd_held_out.begin());
  return t;
}

// --- P + FIR + SMC trained once on the base move: the base move and the paper's cases 1-4 ----------
struct WindowRow {  // our FIR with another window: SSD on the fitted cycle and on the held-out move
  std::size_t n1, n2;
  double ssd, held_out;  // 1e5 U^2
};
struct FirCases {
  Setup ours_setup;  // the setup with our loop's ripple table
  RippleResult ripple;
  FirFit fit_paper, fit_ours;
  double paper_sum{0};             // sum of the paper structure's w^ (0 by eq. 16)
  std::vector<WindowRow> windows;  // n1/n2 against the held-out move
  Moves base, c2;
  CaseResult base_ours, base_paper, r1, r1_plain, r2, r3a, r3b, r3b_plain, p1, p3b;
  ImpactResult r4;
};
inline FirCases fir_cases(const Setup& s, const IlcResult<double>& ours, const Table2& t) {
  FirCases f;
  f.fit_paper = fit_position_fir_window<3, 4>(t.xr_w, t.v_w, t.k1, t.kl, true);
  f.fit_ours = fit_ours_fir(s, ours);
  f.ripple = fit_ripple(s, ours, f.fit_ours);
  f.ours_setup = with_ripple(s, f.ripple);  // our loop with the ripple table
  const Setup& so = f.ours_setup;
  for (double c : f.fit_paper.coeffs) f.paper_sum += c;
  // our structure's n1 and n2 against a move the fit did not see: the fit's own SSD
  // falls with every tap, the held-out one has its least where the structure generalises
  const auto held = run_held_out_ilc(s);
  const auto one = [&]<std::size_t N1, std::size_t N2>(std::index_sequence<N1, N2>) {
    const auto fit =
        fit_increment_fir<N1, N2, true>(ours.xr_counts, ours.vhat_units, s.fir_ridge, s.tail_pole());
    f.windows.push_back(
        {N1, N2, fit.ssd / 1e5,
         increment_fir_ssd<N1, N2, true>(fit.coeffs, s.tail_pole(), held.xr_counts, held.vhat_units) / 1e5});
  };
  one(std::index_sequence<3, 4>{});
  one(std::index_sequence<6, 6>{});
  one(std::index_sequence<10, 8>{});
  one(std::index_sequence<14, 10>{});
  one(std::index_sequence<20, 12>{});
  Setup plain_s = so;  // the same loop without the friction term (the FIR refitted to the base move alone)
  plain_s.friction_move_m = 0.0;
  const FirFit fit_plain = fit_ours_fir(plain_s, ours);
  const auto [base, c1, c2, c3a, c3b] = case_moves(s);
  f.base = base;
  f.c2 = c2;
  const auto& w = f.fit_ours.coeffs;
  f.base_ours = run_case<double>(Config::ours, so, w, base, 0.2);
  f.base_paper = run_case<double>(Config::paper, s, f.fit_paper.coeffs, base, 0.2);
  f.r1 = run_case<double>(Config::ours, so, w, c1, 0.25);
  f.r2 = run_case<double>(Config::ours, so, w, c2, 0.4);
  f.r3a = run_case<double>(Config::ours, so, w, c3a, 0.7);
  f.r3b = run_case<double>(Config::ours, so, w, c3b, 0.7);
  f.r3b_plain = run_case<double>(Config::ours, with_ripple(s, {}), w, c3b, 0.7);
  f.r1_plain = run_case<double>(Config::ours, plain_s, fit_plain.coeffs, c1, 0.25);
  f.r4 = run_impact<double>(Config::ours, so, w, base, 0.3, 0.12);
  f.p1 = run_case<double>(Config::paper, s, f.fit_paper.coeffs, c1, 0.25);
  f.p3b = run_case<double>(Config::paper, s, f.fit_paper.coeffs, c3b, 0.7);
  return f;
}

// --- float and fixed point: the same loops as double ----------------------------------------------
struct ScalarRuns {
  IlcResult<double> ilc_d;
  IlcResult<float> ilc_f;
  IlcResult<Q16> ilc_q;
  CaseResult fir_f, fir_q;
};
inline ScalarRuns scalar_runs(const Setup& s, const FirCases& f) {
  Setup sq = s;
  sq.ilc_cycles = 10;
  return {.ilc_d = run_ilc<double>(sq),
          .ilc_f = run_ilc<float>(sq),
          .ilc_q = run_ilc<Q16>(sq),
          .fir_f = run_case<float>(Config::ours, f.ours_setup, f.fit_ours.coeffs, f.base, 0.2),
          .fir_q = run_case<Q16>(Config::ours, f.ours_setup, f.fit_ours.coeffs, f.base, 0.2)};
}

/// P + ILC (10 cycles) with the encoder's count at the stage's zero moved to `origin_counts` and the
/// stage itself at `physical_m`.
template <class T>
IlcResult<T> ilc_at(Setup s, std::int64_t origin_counts, double physical_m) {
  s.ilc_cycles = 10;
  s.origin_counts = origin_counts;
  return run_ilc<T>(s, {}, physical_m);
}

}  // namespace paper1
