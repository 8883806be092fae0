// SPDX-License-Identifier: MIT
// ptp_tune's logic, as functions (the CLI is ptp_tune.cpp; tests/test_tune.cpp calls these).
// Every step is one of ptp's own design helpers: the tool adds CSV in, headers and reports out.
//
// Units: positions in um, velocities in um/s in the CSV, times in s; the NCTF results are in the
// controller units of docs/paper2.md (um, ms, A), the ILC/FIR results in the units of the log.
#pragma once

#include <ptp/design/feedforward_rows.hpp>
#include <ptp/design/fir_fit.hpp>
#include <ptp/design/ilc_design.hpp>
#include <ptp/design/nctf_design.hpp>
#include <ptp/design/ripple_fit.hpp>
#include <ptp/paper1/friction_feedforward.hpp>
#include <ptp/paper1/one_pole_tail.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "csv.hpp"

namespace tune {

constexpr std::size_t kNctPoints = 256;

inline double sample_period(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// --- nct: Sec. 3.2 steps I and IV from an open-loop step record --------------------------------
struct NctResult {
  ptp::NctTableParams<kNctPoints> nct{};
  double K{0}, alpha_fit{0}, top_speed{0}, notch_hz{0}, d_micro_um{0}, period_ms{0};
  ptp::design::ModeEstimate mode{};  // step IV (notch_hz = 0: no mode in the step)
  bool notch_from_frf{false};        // notch_hz is a measured FRF's resonance (ptp_tune nct --frf)
  std::string mode_method;
  std::string error;       // the record cannot be used
  std::string mode_error;  // step IV failed: a mode it could not estimate, or estimates that disagree
};
/// A number for a message: 4 significant digits.
inline std::string num4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
/// The smallest nonzero change between successive samples: the sensor's count, as logged.
inline double smallest_step(const std::vector<double>& x) {
  double c = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double d = std::fabs(x[i] - x[i - 1]);
    if (d > 0.0 && (c == 0.0 || d < c)) c = d;
  }
  return c;
}
/// Columns: t_s, current_A, position_um, and velocity_um_s or motor_um (motor-side position).
/// The record: the drive at a constant current, then cut to zero; the NCT is the free deceleration.
inline NctResult tune_nct(const Table& t, double chord_per_s) {
  NctResult r;
  const auto& ts = t.col("t_s");
  const auto& cur = t.col("current_A");
  const auto& pos = t.col("position_um");
  const std::size_t n = ts.size();
  if (n < 50) {
    r.error = "need at least 50 samples";
    return r;
  }
  const double T = sample_period(ts) * 1e3;  // ms
  r.period_ms = T;
  if (!(T > 0)) {
    r.error = "t_s must increase";
    return r;
  }
  std::vector<double> v(n, 0.0);
  if (t.index("velocity_um_s") >= 0) {
    for (std::size_t i = 0; i < n; ++i) v[i] = t.col("velocity_um_s")[i] * 1e-3;  // um/ms
  } else if (t.index("motor_um") >= 0) {
    const auto& m = t.col("motor_um");
    for (std::size_t i = 1; i < n; ++i) v[i] = (m[i] - m[i - 1]) / T;
  } else {
    r.error = "need a velocity_um_s or a motor_um column";
    return r;
  }
  std::size_t on = n, cut = n;
  for (std::size_t i = 0; i < n; ++i)
    if (on == n && cur[i] != 0.0) on = i;
  for (std::size_t i = on; i < n; ++i)
    if (cur[i] == 0.0) {
      cut = i;
      break;
    }
  if (on == n || cut == n || cut - on < 10) {
    r.error = "no step found: current_A must go from 0 to a constant and back to 0";
    return r;
  }
  const auto step1 = ptp::design::nct_from_step<kNctPoints>(pos.data(), v.data(), n, on, cut, T, cur[on],
                                                            chord_per_s * 1e-3);
  if (ptp::is_error(step1.status) && step1.status != ptp::Status::ill_conditioned) {
    r.error = std::string("step I: ") + step1.why;
    return r;
  }
  r.nct = step1.nct;
  r.top_speed = step1.top_speed;
  r.K = step1.K;
  r.alpha_fit = step1.alpha_fit;
  // IV: the nut mode. With a motor-side position, from the deflection (position - motor) after the
  // step (ptp::design::nut_mode_from_step: two estimates cross-checked); with only a velocity,
  // from the ringing of the position's second difference (less reliable: a few counts of ringing
  // on a trend), reported as such.
  const double fs = 1000.0 / T;
  if (t.index("motor_um") >= 0) {
    const auto& m = t.col("motor_um");
    std::vector<double> defl;
    for (std::size_t k = on + 1; k < n; ++k) defl.push_back(pos[k] - m[k]);
    const double count = std::max(smallest_step(pos), smallest_step(m));
    const auto step4 = ptp::design::nut_mode_from_step(defl.data(), defl.size(), fs, count);
    r.mode = step4.mode;
    r.mode_method = "deflection (position - motor), zero crossings and spectrum cross-checked";
    r.notch_hz = step4.notch_hz;
    r.d_micro_um = step4.d_micro;
    if (ptp::is_error(step4.status))
      r.mode_error = std::string("step IV: ") + step4.why + " (a swing of " + num4(step4.swing_counts) +
                     " counts; " + num4(r.mode.crossings_hz) + " Hz by zero crossings, " +
                     num4(r.mode.spectral_hz) +
                     " Hz by the spectrum): record a longer or larger open-loop step";
  } else {
    std::vector<double> acc;
    for (std::size_t k = on + 1; k + 1 < std::min(n, on + 400); ++k)
      acc.push_back(pos[k + 1] - 2 * pos[k] + pos[k - 1]);
    const auto vib = ptp::design::vibration(acc.data(), acc.size(), fs, 10);
    r.mode_method = "second difference of the position (no motor_um column: less reliable)";
    r.mode.status = vib.status;
    if (ptp::is_ok(vib.status)) {
      r.notch_hz = vib.freq_hz;
      const double wT = 6.283185307179586 * vib.freq_hz * T * 1e-3;
      r.d_micro_um = 2.0 * vib.amplitude / (2.0 - 2.0 * std::cos(wT));
    }
  }
  return r;
}

// --- pi: Sec. 3.2 steps II and III from a logged proportional-gain sweep ------------------------
struct PiRun {
  double run{0}, kpu{0};  // the run's id and its ultimate gain (0: it never oscillated)
  std::size_t gains{0};   // rows in the run
};
struct PiResult {
  double kpu{0};
  std::vector<PiRun> runs;  // one per value of the `run` column (one run when there is none)
  ptp::design::PiGains gains{};
  std::string error;
};
/// Columns: kp, current_pp_A (peak-to-peak of the current once settled, one row per gain), and
/// optionally `run`: several sweeps in one file (paper 2 sweeps each axis in the macro and the
/// micro-dynamic range; one parameter set serves all of them, so the smallest K_Pu counts).
/// Oscillation: current_pp_A > 0.5 u_s. A run's K_Pu: the geometric midpoint between its largest
/// stable gain below its smallest oscillating one (rows in any order: a grid, a bisection, both).
inline PiResult tune_pi(const Table& t, double K, double alpha_per_s, double zeta, double margin,
                        double u_s) {
  PiResult r;
  const bool has_run = t.index("run") >= 0;
  std::map<double, std::vector<std::pair<double, double>>> runs;
  for (std::size_t i = 0; i < t.rows(); ++i)
    runs[has_run ? t.col("run")[i] : 0.0].emplace_back(t.col("kp")[i], t.col("current_pp_A")[i]);
  for (auto& [id, rows] : runs) {
    PiRun run{id, 0.0, rows.size()};
    double first_osc = 0;
    for (const auto& [kp, pp] : rows)
      if (pp > 0.5 * u_s && (first_osc == 0 || kp < first_osc)) first_osc = kp;
    double last_stable = 0;
    for (const auto& [kp, pp] : rows)
      if (!(pp > 0.5 * u_s) && kp < first_osc && kp > last_stable) last_stable = kp;
    if (first_osc > 0 && !(last_stable > 0)) {  // K_Pu lies below the sweep: nothing to bracket it
      r.error = "run " + std::to_string(static_cast<long>(id)) + " oscillates at every gain tried (from kp " +
                std::to_string(first_osc) + "): its ultimate gain is below the sweep (lower the smallest kp)";
      return r;
    }
    if (first_osc > 0) run.kpu = std::sqrt(last_stable * first_osc);
    r.runs.push_back(run);
    if (run.kpu > 0 && (r.kpu == 0 || run.kpu < r.kpu)) r.kpu = run.kpu;
  }
  if (!(r.kpu > 0)) {
    r.error = "no oscillating gain in the sweep (raise the largest kp)";
    return r;
  }
  for (const auto& run : r.runs)
    if (run.kpu == 0) {
      r.error = "run " + std::to_string(static_cast<long>(run.run)) +
                " never oscillates (raise its largest kp): its ultimate gain may be the smallest";
      return r;
    }
  r.gains = ptp::design::pi_gains_from_kpu(K, alpha_per_s * 1e-3, zeta, r.kpu, margin);
  if (ptp::is_error(r.gains.status)) r.error = std::string("gains: ") + ptp::to_string(r.gains.status);
  return r;
}

// --- ilc: eqs. 9-12 from FRF points ---------------------------------------------------------------
struct IlcRow {
  int tau{0};
  double k{0}, band9{0}, band10{0}, factor_low{0};
};
/// The move the ILC is to learn (position units of the FRF): rest, a fifth-order move of
/// `distance` in `duration_s` after `pre_roll_s`, rest, in a cycle of `cycle_s` (0: the
/// pre-roll, the move and 100 ms of rest). The tolerances are the targets the predicted error
/// is scored against (0: 1 % of the distance during the move and 0.25 % from 3 ms after it,
/// paper 1's 20 um and 5 um on its 2 mm move).
struct IlcMove {
  double distance{0}, duration_s{0};
  double pre_roll_s{0.020}, cycle_s{0};
  double move_tolerance{0}, settle_tolerance{0};
  unsigned warm_cycles{40};      ///< the warm start: what this many cycles learn on the FRF (0: none)
  std::size_t learning_taps{1};  ///< the learning filter's taps tried where eq. 4 misses (1: eq. 4 only)
  /// the learning window: learn the move and this long after it settles (IlcSearchParams::
  /// learn_after_s; 0 = the whole cycle). 60 ms: three time constants of paper 1's drive integral
  /// corner, as ptp_paper1's procedure (ilc.learn_after_ms)
  double learn_after_s{0.060};
};
/// The longest cycle ptp_tune designs for, in samples (choose_ilc's work arrays).
inline constexpr std::size_t kTuneIlcCapacity = 1024;
struct IlcResult {
  std::vector<IlcRow> rows;
  IlcRow best{};
  double unity_hz{0};
  bool has_choice{false};  // a move was given: choose_ilc's design
  ptp::design::IlcChoice choice{};
  std::size_t cycle_samples{0};
  std::vector<double> warm;  // ilc_model_learned of the choice (empty: none asked for)
  std::string error;
};
/// choose_ilc on the move's cycle (IlcParams::cycle_samples of the Ilc that runs it).
inline void choose_for_move(const std::vector<ptp::design::FrfPoint>& frf, double kp, double period_s,
                            const IlcMove& mv, IlcResult& r) {
  const double cycle_s = mv.cycle_s > 0 ? mv.cycle_s : mv.pre_roll_s + mv.duration_s + 0.1;
  const auto n = static_cast<std::size_t>(std::lround(std::max(cycle_s, 0.0) / period_s));
  const auto pre = static_cast<double>(std::lround(mv.pre_roll_s / period_s));  // samples
  ptp::design::IlcSearchParams sp;
  sp.move_tolerance = mv.move_tolerance > 0 ? mv.move_tolerance : 0.01 * std::fabs(mv.distance);
  sp.settle_tolerance = mv.settle_tolerance > 0 ? mv.settle_tolerance : 0.0025 * std::fabs(mv.distance);
  sp.learning_taps = mv.learning_taps;
  sp.learn_after_s = mv.learn_after_s;
  const auto settle_from =
      static_cast<std::size_t>(std::lround((mv.pre_roll_s + mv.duration_s + 0.003) / period_s));
  if (!(mv.duration_s > 0) || !(mv.distance != 0) || !(mv.pre_roll_s >= 0) || !(mv.cycle_s >= 0)) {
    r.error = "the move needs a distance != 0, a duration > 0, a pre-roll >= 0 and a cycle >= 0";
  } else if (mv.pre_roll_s + mv.duration_s + 0.003 >= cycle_s) {
    r.error = "the cycle (--cycle-s) ends before 3 ms after the move (--pre-roll-s + --move-s)";
  } else if (n > kTuneIlcCapacity) {
    r.error = "the cycle is " + std::to_string(n) + " samples, more than " +
              std::to_string(kTuneIlcCapacity) + " (a shorter cycle or a lower rate)";
  } else {
    std::array<double, kTuneIlcCapacity> ref{};
    for (std::size_t k = 0; k < n; ++k) {
      const double u = std::clamp((static_cast<double>(k) - pre) * period_s / mv.duration_s, 0.0, 1.0);
      ref[k] = mv.distance * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    }
    r.cycle_samples = n;
    r.choice = ptp::design::choose_ilc(std::span<const ptp::design::FrfPoint>(frf), kp, period_s, ref,
                                       std::min(settle_from, n - 1), sp, n);
    if (ptp::is_usable(r.choice.status) && mv.warm_cycles > 0) {
      std::array<double, kTuneIlcCapacity> v{};
      const ptp::Status ws = ptp::design::ilc_model_learned(std::span<const ptp::design::FrfPoint>(frf), kp,
                                                            period_s, ref, r.choice, mv.warm_cycles, v, n);
      if (ptp::is_error(ws))
        r.error = std::string("the warm start (ilc_model_learned): ") + ptp::to_string(ws);
      else
        r.warm.assign(v.begin(), v.begin() + static_cast<long>(n));
    }
  }
  if (r.error.empty() && r.cycle_samples > 0 && ptp::is_error(r.choice.status))
    r.error = std::string("choose_ilc: ") + ptp::to_string(r.choice.status) +
              (r.choice.status == ptp::Status::diverging
                   ? " (no design keeps |F| <= 1.0025 at every measured point)"
               : r.choice.status == ptp::Status::inconsistent
                   ? " (the P loop is unstable with this Kp on the FRF: gain margin " +
                         std::to_string(r.choice.gain_margin) + " at " +
                         std::to_string(r.choice.gain_margin_hz) + " Hz; lower --kp)"
                   : "");
  r.has_choice = r.error.empty();
}
/// Columns: freq_hz, magnitude, phase_rad (G = position / velocity command, in controller units).
/// With a move: also choose_ilc's (k, tau, band) for it (the exact factor and the predicted error).
inline IlcResult tune_ilc(const Table& t, double kp, double period_s, int max_tau,
                          const IlcMove* move = nullptr) {
  IlcResult r;
  std::vector<ptp::design::FrfPoint> frf;
  for (std::size_t i = 0; i < t.rows(); ++i)
    frf.push_back({t.col("freq_hz")[i], t.col("magnitude")[i], t.col("phase_rad")[i]});
  std::sort(frf.begin(), frf.end(), [](const auto& a, const auto& b) { return a.freq_hz < b.freq_hz; });
  if (frf.size() < 3 || !(frf.front().freq_hz > 0) || !(kp > 0)) {
    r.error = "need >= 3 FRF points above 0 Hz and kp > 0";
    return r;
  }
  for (const auto& g : frf)
    if (kp * g.magnitude < 1.0) {
      r.unity_hz = g.freq_hz;
      break;
    }
  for (int tau = 0; tau <= max_tau; ++tau) {
    IlcRow row;
    row.tau = tau;
    const double ts = tau * period_s;
    row.k = ptp::design::optimal_learning_gain(frf.front(), kp, ts);  // eq. 11 at the lowest frequency
    row.band9 = ptp::design::learning_band_exact(frf, kp, row.k, ts);
    row.band10 = ptp::design::learning_band_model_free(kp, row.k, ts);
    row.factor_low = ptp::design::ilc_factor(frf.front(), kp, row.k, ts);
    r.rows.push_back(row);
    if (row.k > 0 && (r.best.k <= 0 || row.band9 > r.best.band9)) r.best = row;
  }
  if (!(r.best.k > 0)) r.error = "no tau gives a positive eq. 11 gain";
  if (r.error.empty() && move != nullptr) choose_for_move(frf, kp, period_s, *move, r);
  return r;
}

// --- fir: eqs. 14-16 from a logged ILC cycle, n1 and n2 chosen on another ----------------------------
/// One logged ILC cycle (columns xr, vhat) and the window [a, b] a fit or a score uses.
struct FirCycle {
  const std::vector<double>* xr{nullptr};
  const std::vector<double>* v{nullptr};
  std::size_t a{0}, b{0};
};
/// eq. 13's regressor i at sample k: x_r(k - n1 + 1 + i), held at the cycle's ends.
inline double fir_regressor(const FirCycle& c, int n1, std::size_t k, std::size_t i) {
  const long j = static_cast<long>(k) - n1 + 1 + static_cast<long>(i);
  return (*c.xr)[static_cast<std::size_t>(std::clamp<long>(j, 0, static_cast<long>(c.xr->size()) - 1))];
}
inline double fir_output(const std::vector<double>& w, int n1, const FirCycle& c, std::size_t k) {
  double y = 0;
  for (std::size_t i = 0; i < w.size(); ++i) y += w[i] * fir_regressor(c, n1, k, i);
  return y;
}
/// SSD between the FIR's output and the learned signal over the cycle's window.
inline double fir_ssd(const std::vector<double>& w, int n1, const FirCycle& c) {
  double ssd = 0;
  for (std::size_t k = c.a; k <= c.b; ++k) {
    const double d = fir_output(w, n1, c, k) - (*c.v)[k];
    ssd += d * d;
  }
  return ssd;
}
template <std::size_t N>
bool fit_n(const FirCycle& c, int n1, bool eq16, std::vector<double>& out) {
  ptp::design::LeastSquares<N> ls;
  for (std::size_t k = c.a; k <= c.b; ++k) {
    std::array<double, N> r{};
    for (std::size_t i = 0; i < N; ++i) r[i] = fir_regressor(c, n1, k, i);
    if (ptp::is_error(ls.add(r, (*c.v)[k]))) return false;  // a non-finite log value
  }
  std::array<double, N> w{};
  if (ptp::is_error(ls.solve(w))) return false;
  if (eq16 && ptp::is_error(ptp::design::remove_dc_gain(w))) return false;
  out.assign(w.begin(), w.end());
  return true;
}
/// Runtime tap count -> the compile-time LeastSquares<N> (N <= 32).
template <std::size_t N = 1>
bool fit_dispatch(std::size_t n, const FirCycle& c, int n1, bool eq16, std::vector<double>& out) {
  if constexpr (N > 32) {
    return false;
  } else {
    if (n == N) return fit_n<N>(c, n1, eq16, out);
    return fit_dispatch<N + 1>(n, c, n1, eq16, out);
  }
}
struct FirRow {
  int n1{0}, n2{0};
  double ssd{-1};       // eq. 15's fit on the logged cycle (-1: ill-conditioned)
  double held_out{-1};  // the eq. 16 coefficients on the validation cycle (-1: none given)
};
struct FirResult {
  std::vector<std::pair<int, double>> ssd;  // n2, SSD (eq. 15) at the chosen n1
  std::vector<FirRow> rows;                 // every (n1, n2) tried
  int n1{0}, n2{0};
  bool validated{false};  // n1 and n2 chosen by the held-out error
  std::vector<double> w;  // eq. 16 applied
  std::string error;
};
/// The window [k1, kl] of a cycle (kl < 0: to its end), checked against the taps.
inline bool fir_window(const Table& t, long k1, long kl, std::size_t taps, FirCycle& c, std::string& err) {
  c.xr = &t.col("xr");
  c.v = &t.col("vhat");
  c.a = static_cast<std::size_t>(std::max(0L, k1));
  c.b = kl < 0 ? c.xr->size() - 1 : std::min(c.xr->size() - 1, static_cast<std::size_t>(kl));
  if (c.b <= c.a || c.b - c.a + 1 < taps) {
    err = "a window needs at least n1 + n2max samples";
    return false;
  }
  return true;
}
/// Columns: xr, vhat (one ILC cycle: the reference and the learned signal, any consistent units).
/// Without `validation`: n1 as given, n2 of least SSD over [k1, kl] (or n2_choice), as Table 2.
/// With it (another move's learned cycle, window [vk1, vkl]): every n1 in [n1, n1max] and n2 in
/// [0, n2max] is fitted on the first cycle and scored on the second, and the pair of least
/// held-out SSD is chosen (a fit's own SSD only falls with more taps; a held-out one need not).
inline FirResult tune_fir(const Table& t, int n1, int n2max, int n2_choice, long k1, long kl,
                          const Table* validation = nullptr, long vk1 = 0, long vkl = -1, int n1max = 0) {
  FirResult r;
  n1max = std::max(n1max, n1);
  if (n1 < 1 || n2max < 0 || n1max + n2max > 32) {
    r.error = "need 1 <= n1 and n1max + n2max <= 32";
    return r;
  }
  const auto taps = static_cast<std::size_t>(n1max + n2max);
  FirCycle fit, val;
  if (!fir_window(t, k1, kl, taps, fit, r.error)) return r;
  r.validated = validation != nullptr;
  if (r.validated && !fir_window(*validation, vk1, vkl, taps, val, r.error)) {
    r.error = "validation: " + r.error;
    return r;
  }
  double best = -1;
  r.n1 = n1;
  for (int a = n1; a <= (r.validated ? n1max : n1); ++a)
    for (int n2 = 0; n2 <= n2max; ++n2) {
      FirRow row{a, n2};
      std::vector<double> w;
      if (fit_dispatch(static_cast<std::size_t>(a + n2), fit, a, false, w)) row.ssd = fir_ssd(w, a, fit);
      if (r.validated && fit_dispatch(static_cast<std::size_t>(a + n2), fit, a, true, w))
        row.held_out = fir_ssd(w, a, val);
      r.rows.push_back(row);
      const double score = r.validated ? row.held_out : row.ssd;
      if (score >= 0 && (best < 0 || score < best)) {
        best = score;
        r.n1 = a;
        r.n2 = n2;
      }
    }
  if (best < 0) {
    r.error = "every fit is ill-conditioned";
    return r;
  }
  if (n2_choice >= 0 && !r.validated) r.n2 = n2_choice;
  for (const auto& row : r.rows)
    if (row.n1 == r.n1) r.ssd.emplace_back(row.n2, row.ssd);
  if (!fit_dispatch(static_cast<std::size_t>(r.n1 + r.n2), fit, r.n1, true, r.w))
    r.error = "the fit is ill-conditioned";
  return r;
}

// --- ff: our feedforward on increments, its tail and the friction term -------------------------
/// The points of the ripple table ptp_tune ff writes (RippleFeedforward<T, kRipplePoints, 1>).
constexpr std::size_t kRipplePoints = 64;
using RippleDesign = ptp::design::RippleFit<kRipplePoints>;

/// The regressors of FirIncrement<n1, n2> (x_r(k + j) - x_r(k + j - 1), j = -(n1-1) ... n2, the
/// cycle's ends held), OnePoleTail (its state at the pole; none at pole 0) and FrictionFeedforward
/// (its s - l at the tail's pole and the band, lead 1), computed with the blocks themselves so
/// that the fit and the loop agree. With `ripple`, also RippleFeedforward's first harmonic at
/// x = x_r(k + 1) (RippleFit::harmonic_row), and its constants where the FIR does not span them.
struct FfRows {
  int n1{0}, n2{0};
  ptp::design::FeedforwardRows base;  // the library's rows (ptp_paper1 fits with them too)
  std::vector<double> work;           // their tail and friction columns
  const RippleDesign* ripple{nullptr};
  bool ripple_d2{false}, ripple_d1{false};  // the constants of g_a and g_v as columns
  FfRows(const std::vector<double>& x, int a, int b, double pole, bool with_friction, double band,
         const RippleDesign* rp = nullptr)
      : n1(a), n2(b), ripple(rp), ripple_d2(rp != nullptr && b < 2), ripple_d1(rp != nullptr && b < 1) {
    const ptp::design::FeedforwardColumns c{.n1 = static_cast<std::size_t>(a),
                                            .n2 = static_cast<std::size_t>(b),
                                            .tail = pole > 0.0,
                                            .tail_pole = pole,
                                            .friction = with_friction,
                                            .friction_band = band,
                                            .friction_lead = 1};
    work.resize(ptp::design::FeedforwardRows::work_size(x.size(), c));
    status = base.set(x, c, work);
  }
  ptp::Status status{ptp::Status::not_ready};  // the rows' (tune_ff stops on an error)
  FfRows(FfRows&&) noexcept = default;         // the rows keep pointing at work's buffer, which moves along
  FfRows(const FfRows&) = delete;
  FfRows& operator=(const FfRows&) = delete;
  FfRows& operator=(FfRows&&) = delete;
  [[nodiscard]] double at(long k) const { return base.at(k); }
  [[nodiscard]] std::size_t size() const {
    return base.columns() + (ripple != nullptr ? 4 : 0) + (ripple_d2 ? 1 : 0) + (ripple_d1 ? 1 : 0);
  }
  /// The reference at x = x_r(k + 1) and its difference and second difference there, as
  /// RippleFeedforward<T, M, 1> takes them.
  void ripple_inputs(long k, double& x, double& d1, double& d2) const {
    x = at(k + 1);
    d1 = x - at(k);
    d2 = (at(k + 2) - x) - d1;
  }
  [[nodiscard]] std::vector<double> operator()(long k) const {
    std::vector<double> r(base.columns());
    base.row(k, r);
    if (ripple != nullptr) {
      double x = 0, d1 = 0, d2 = 0;
      ripple_inputs(k, x, d1, d2);
      const auto h = ripple->harmonic_row(x, d1, d2);
      r.insert(r.end(), h.begin(), h.end());
      if (ripple_d2) r.push_back(d2);
      if (ripple_d1) r.push_back(d1);
    }
    return r;
  }
};
inline double ff_predict(const std::vector<double>& c, const std::vector<double>& row) {
  double v = 0.0;
  for (std::size_t i = 0; i < row.size() && i < c.size(); ++i) v += c[i] * row[i];
  return v;
}
template <std::size_t N>
ptp::Status ff_fit_n(const std::vector<FfRows>& rows, const std::vector<const std::vector<double>*>& v,
                     double ridge, std::vector<double>& out) {
  ptp::design::LeastSquares<N> ls;
  for (std::size_t c = 0; c < rows.size(); ++c)
    for (long k = 0; k < static_cast<long>(v[c]->size()); ++k) {
      const auto r = rows[c](k);
      std::array<double, N> a{};
      std::copy(r.begin(), r.end(), a.begin());
      if (const ptp::Status s = ls.add(a, (*v[c])[static_cast<std::size_t>(k)]); ptp::is_error(s)) return s;
    }
  std::array<double, N> w{};
  const ptp::Status s = ls.solve(w, ridge);
  out.assign(w.begin(), w.end());
  return s;
}
template <std::size_t N = 1>
ptp::Status ff_fit(std::size_t n, const std::vector<FfRows>& rows,
                   const std::vector<const std::vector<double>*>& v, double ridge, std::vector<double>& out) {
  if constexpr (N > 40) {  // 32 taps, the tail, the friction term and the ripple's 6
    return ptp::Status::invalid_parameter;
  } else {
    if (n == N) return ff_fit_n<N>(rows, v, ridge, out);
    return ff_fit<N + 1>(n, rows, v, ridge, out);
  }
}
struct FfResult {
  std::vector<double> c;                   ///< FirIncrement's n1 + n2 coefficients
  double tail_pole{0}, tail_gain{0};       ///< OnePoleTail (pole 0: none)
  bool friction{false};                    ///< fitted on a second cycle
  double friction_gain{0}, band{1};        ///< FrictionFeedforward (with the tail's pole)
  double ssd{0}, ssd_also{0};              ///< on the first cycle, on the second (with the table)
  double held_out{-1};                     ///< on the validation cycle (-1: none)
  double peak_rate{0}, peak_rate_also{0};  ///< max |increment| of each cycle's reference
  /// the ripple table (RippleFeedforward<T, kRipplePoints, 1>) when places were given
  bool ripple{false};
  ptp::RippleFeedforwardParams<kRipplePoints> ripple_params{};
  double ripple_accel_amplitude{0}, ripple_rate_amplitude{0};
  double ssd_places{0}, ssd_places_without{0};  ///< over every place, with the table and without
  std::string error;
};
inline double peak_increment(const std::vector<double>& x) {
  double m = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) m = std::max(m, std::fabs(x[k] - x[k - 1]));
  return m;
}
/// Columns xr, vhat of one learned ILC cycle (and, with `also`, of a second move of another speed:
/// the friction term is then fitted with the rest on both). `tail_pole` = exp(-kvi T) (0: no
/// tail, and then no friction term: it needs the pole), `band` in the log's position unit per
/// sample, `ridge` relative (LeastSquares).
/// With `places` (the same move learned at other places over one `pitch`, in the log's position
/// unit; the first cycle is one place), the ripple table's first harmonic is fitted together
/// with the rest over every cycle (its point 0 at position 0; the positions are the logs' own xr).
inline FfResult tune_ff(const Table& t, const Table* also, const Table* validation, int n1, int n2,
                        double tail_pole, double band, double ridge,
                        const std::vector<const Table*>& places = {}, double pitch = 0.0) {
  FfResult r;
  if (!places.empty() && !(pitch > 0.0 && std::isfinite(pitch))) {
    r.error = "the ripple table needs its pitch (--ripple-pitch > 0, the log's position unit)";
    return r;
  }
  if (n1 < 1 || n2 < 0 || n1 + n2 > 32) {
    r.error = "need 1 <= n1, 0 <= n2 and n1 + n2 <= 32";
    return r;
  }
  if (!(tail_pole >= 0.0 && tail_pole < 1.0) || !(band > 0.0) || !(ridge >= 0.0)) {
    r.error = "need a tail pole in [0, 1) (--tail-corner >= 0), --friction-band > 0 and --ridge >= 0";
    return r;
  }
  r.friction = also != nullptr;
  if (r.friction && !(tail_pole > 0.0)) {
    r.error = "the friction term needs the tail's pole (--tail-corner > 0)";
    return r;
  }
  const auto& xr = t.col("xr");
  r.peak_rate = peak_increment(xr);
  if (r.friction) {
    r.peak_rate_also = peak_increment(also->col("xr"));
    if (std::fabs(r.peak_rate_also - r.peak_rate) < 0.1 * std::max(r.peak_rate, r.peak_rate_also)) {
      r.error = "--also must be a move of another speed (peak reference increments " +
                std::to_string(r.peak_rate) + " and " + std::to_string(r.peak_rate_also) +
                " are within 10 %): the friction term is what does not grow with the speed";
      return r;
    }
  }
  if (xr.size() < static_cast<std::size_t>(n1 + n2) + 2) {
    r.error = "a cycle needs more samples than n1 + n2";
    return r;
  }
  // every cycle given, and with places the ripple's columns: one least-squares fit of all the
  // blocks together (fitted apart, the FIR took the first place's ripple as a pattern in time and
  // the friction gain a share of it)
  const RippleDesign design(places.empty() ? 65536.0 : pitch, 0.0);
  const RippleDesign* rp = places.empty() ? nullptr : &design;
  std::vector<const Table*> cycles{&t};
  if (r.friction) cycles.push_back(also);
  cycles.insert(cycles.end(), places.begin(), places.end());
  std::vector<FfRows> rows;
  std::vector<const std::vector<double>*> v;
  for (const Table* c : cycles) {
    rows.emplace_back(c->col("xr"), n1, n2, tail_pole, r.friction, band, rp);
    if (ptp::is_error(rows.back().status)) {
      r.error =
          std::string("the fit's rows (design::FeedforwardRows): ") + ptp::to_string(rows.back().status);
      return r;
    }
    v.push_back(&c->col("vhat"));
  }
  std::vector<double> w;
  const ptp::Status s = ff_fit(rows[0].size(), rows, v, ridge, w);
  if (ptp::is_error(s)) {
    r.error = std::string("the fit: ") + ptp::to_string(s);
    return r;
  }
  const auto n = static_cast<std::size_t>(n1 + n2);
  r.c.assign(w.begin(), w.begin() + static_cast<long>(n));
  r.tail_pole = tail_pole;
  r.tail_gain = tail_pole > 0.0 ? w[n] : 0.0;
  r.friction_gain = r.friction ? w[n + 1] : 0.0;
  r.band = band;
  const auto ssd = [&](const FfRows& rw, const std::vector<double>& vh) {
    double e2 = 0.0;
    for (long k = 0; k < static_cast<long>(vh.size()); ++k) {
      const double e = ff_predict(w, rw(k)) - vh[static_cast<std::size_t>(k)];
      e2 += e * e;
    }
    return e2;
  };
  // the whole feedforward's (with the table when there is one, at each log's own positions)
  r.ssd = ssd(rows[0], *v[0]);
  if (r.friction) r.ssd_also = ssd(rows[1], *v[1]);
  if (validation != nullptr)
    r.held_out =
        ssd(FfRows(validation->col("xr"), n1, n2, tail_pole, r.friction, band, rp), validation->col("vhat"));
  if (places.empty()) return r;
  // the table from the harmonics' weights (the constants are the FIR's where it spans them)
  const FfRows& r0 = rows[0];
  std::size_t at = r0.base.columns();  // the FIR, the tail and the friction term come first
  std::array<double, 6> g{};           // {s, c, b} of g_a, then of g_v
  g[0] = w[at++];
  g[1] = w[at++];
  g[3] = w[at++];
  g[4] = w[at++];
  if (r0.ripple_d2) g[2] = w[at++];
  if (r0.ripple_d1) g[5] = w[at++];
  ptp::RippleFeedforward<double, kRipplePoints, 1> block;  // the table as the block applies it
  ptp::Status st = design.table(g, r.ripple_params);
  if (!ptp::is_error(st)) st = block.set_params(r.ripple_params);
  if (ptp::is_error(st)) {
    r.error = std::string("the ripple table: ") + ptp::to_string(st);
    return r;
  }
  r.ripple = true;
  r.ripple_accel_amplitude = RippleDesign::amplitude(r.ripple_params, true);
  r.ripple_rate_amplitude = RippleDesign::amplitude(r.ripple_params, false);
  // over the first place and the others: what the blocks before the table leave, and what the
  // table as the block applies it leaves of that
  std::vector<const Table*> all{&t};
  all.insert(all.end(), places.begin(), places.end());
  for (const Table* p : all) {
    const FfRows rw(p->col("xr"), n1, n2, tail_pole, r.friction, band);  // without the table
    const auto& vh = p->col("vhat");
    for (long k = 0; k < static_cast<long>(vh.size()); ++k) {
      double x = 0, d1 = 0, d2 = 0;
      rw.ripple_inputs(k, x, d1, d2);
      const double res = vh[static_cast<std::size_t>(k)] - ff_predict(w, rw(k));
      const ptp::Position xp = ptp::Position::from_double(x);  // the log's xr: counts
      const double e = res - (block.accel_gain_at(xp) * d2 + block.rate_gain_at(xp) * d1);
      r.ssd_places_without += res * res;
      r.ssd_places += e * e;
    }
  }
  return r;
}

}  // namespace tune
