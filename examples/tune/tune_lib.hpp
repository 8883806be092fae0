// ptp_tune's logic, as functions (the CLI is ptp_tune.cpp; tests/test_tune.cpp calls these).
// Every step is one of ptp's own design helpers: the tool adds CSV in, headers and reports out.
//
// Units: positions in um, velocities in um/s in the CSV, times in s; the NCTF results are in the
// controller units of docs/paper2.md (um, ms, A), the ILC/FIR results in the units of the log.
#pragma once

#include <ptp/design/fir_fit.hpp>
#include <ptp/design/ilc_design.hpp>
#include <ptp/design/nctf_design.hpp>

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
  ptp::design::ModeEstimate mode{};  // step IV (notch_hz = 0: no mode found, or the estimates disagreed)
  std::string mode_method;
  std::string error;
};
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
  std::size_t first = 0;
  const std::size_t nd = ptp::design::free_deceleration(v.data(), n, cut, first);
  if (nd < 5) {
    r.error = "no free deceleration after the drive was cut";
    return r;
  }
  const double span = std::fabs(pos[first + nd - 1] - pos[first]);
  const ptp::Status s = ptp::design::build_nct<kNctPoints>(
      pos.data() + first, v.data() + first, nd, span / (kNctPoints - 1) * 1.02, chord_per_s * 1e-3, r.nct);
  if (ptp::is_error(s)) {
    r.error = std::string("NCT: ") + ptp::to_string(s);
    return r;
  }
  r.top_speed = r.nct.rate[kNctPoints - 1];
  const auto fit = ptp::design::fit_first_order(v.data() + on + 1, cut - on - 1, T, cur[on]);
  r.K = fit.K;
  r.alpha_fit = fit.alpha;
  // IV: the nut mode. With a motor-side position, from the deflection (position - motor) over
  // 60 ms after the step, two estimates cross-checked (ptp::design::estimate_mode); with only a
  // velocity, from the ringing of the position's second difference (less reliable: a few
  // counts of ringing on a trend), reported as such.
  const double fs = 1000.0 / T;
  if (t.index("motor_um") >= 0) {
    const auto& m = t.col("motor_um");
    std::vector<double> defl;
    for (std::size_t k = on + 1; k < std::min(n, on + 1 + static_cast<std::size_t>(60.0 / T)); ++k)
      defl.push_back(pos[k] - m[k]);
    r.mode = ptp::design::estimate_mode(defl.data(), defl.size(), fs, 50.0, 0.45 * fs);
    r.mode_method = "deflection (position - motor), zero crossings and spectrum cross-checked";
    if (ptp::is_ok(r.mode.status)) {
      r.notch_hz = r.mode.freq_hz;
      r.d_micro_um = 2.0 * r.mode.amplitude;
    }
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
    if (first_osc > 0) run.kpu = last_stable > 0 ? std::sqrt(last_stable * first_osc) : first_osc;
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
/// `distance` in `duration_s` after `pre_roll` samples, rest. The tolerances are the targets
/// the predicted error is scored against (0: 1 % of the distance during the move and 0.25 %
/// from 3 ms after it, paper 1's 20 um and 5 um on its 2 mm move).
struct IlcMove {
  double distance{0}, duration_s{0};
  int pre_roll{20};
  double move_tolerance{0}, settle_tolerance{0};
};
struct IlcResult {
  std::vector<IlcRow> rows;
  IlcRow best{};
  double unity_hz{0};
  bool has_choice{false};  // a move was given: choose_ilc's design
  ptp::design::IlcChoice choice{};
  std::size_t cycle_samples{0};
  std::string error;
};
/// choose_ilc on the smallest cycle (256 or 1024 samples) that holds the move and 100 ms of rest.
inline void choose_for_move(const std::vector<ptp::design::FrfPoint>& frf, double kp, double period_s,
                            const IlcMove& mv, IlcResult& r) {
  const auto move_n = static_cast<std::size_t>(std::ceil(mv.duration_s / period_s));
  const std::size_t need = static_cast<std::size_t>(std::max(mv.pre_roll, 0)) + move_n +
                           static_cast<std::size_t>(std::ceil(0.1 / period_s));
  ptp::design::IlcSearchParams sp;
  sp.move_tolerance = mv.move_tolerance > 0 ? mv.move_tolerance : 0.01 * std::fabs(mv.distance);
  sp.settle_tolerance = mv.settle_tolerance > 0 ? mv.settle_tolerance : 0.0025 * std::fabs(mv.distance);
  const auto settle_from = static_cast<std::size_t>(mv.pre_roll) + move_n +
                           static_cast<std::size_t>(std::lround(0.003 / period_s));
  const auto run = [&]<std::size_t N>(std::integral_constant<std::size_t, N>) {
    std::array<double, N> ref{};
    for (std::size_t k = 0; k < N; ++k) {
      const double u =
          std::clamp((static_cast<double>(k) - mv.pre_roll) * period_s / mv.duration_s, 0.0, 1.0);
      ref[k] = mv.distance * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    }
    r.cycle_samples = N;
    r.choice = ptp::design::choose_ilc(std::span<const ptp::design::FrfPoint>(frf), kp, period_s, ref,
                                       std::min(settle_from, N - 1), sp);
  };
  if (!(mv.duration_s > 0) || !(mv.distance != 0) || mv.pre_roll < 0) {
    r.error = "the move needs a distance != 0, a duration > 0 and a pre-roll >= 0";
  } else if (need <= 256) {
    run(std::integral_constant<std::size_t, 256>{});
  } else if (need <= 1024) {
    run(std::integral_constant<std::size_t, 1024>{});
  } else {
    r.error = "the move and 100 ms of rest need more than 1024 samples (a shorter move or a lower rate)";
  }
  if (r.error.empty() && ptp::is_error(r.choice.status))
    r.error = std::string("choose_ilc: ") + ptp::to_string(r.choice.status) +
              (r.choice.status == ptp::Status::diverging
                   ? " (no design keeps |F| <= 1.0025 at every measured point)"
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

// --- fir: eqs. 14-16 from a logged ILC cycle ---------------------------------------------------------
struct FirResult {
  std::vector<std::pair<int, double>> ssd;  // n2, SSD (eq. 15)
  int n2{0};
  std::vector<double> w;  // eq. 16 applied
  std::string error;
};
template <std::size_t N>
double fit_n(const std::vector<double>& xr, const std::vector<double>& v, int n1, std::size_t k1,
             std::size_t kl, bool eq16, std::vector<double>* out) {
  ptp::design::LeastSquares<N> ls;
  const auto at = [&](long k) {
    return xr[static_cast<std::size_t>(std::clamp<long>(k, 0, static_cast<long>(xr.size()) - 1))];
  };
  const auto row = [&](std::size_t k) {
    std::array<double, N> r{};
    for (std::size_t i = 0; i < N; ++i) r[i] = at(static_cast<long>(k) - n1 + 1 + static_cast<long>(i));
    return r;
  };
  for (std::size_t k = k1; k <= kl; ++k)
    if (ptp::is_error(ls.add(row(k), v[k]))) return -1.0;  // a non-finite log value
  std::array<double, N> w{};
  if (ptp::is_error(ls.solve(w))) return -1.0;
  if (eq16 && ptp::is_error(ptp::design::remove_dc_gain(w))) return -1.0;
  double ssd = 0;
  for (std::size_t k = k1; k <= kl; ++k) {
    const auto r = row(k);
    double y = 0;
    for (std::size_t i = 0; i < N; ++i) y += w[i] * r[i];
    ssd += (y - v[k]) * (y - v[k]);
  }
  if (out != nullptr) out->assign(w.begin(), w.end());
  return ssd;
}
/// Runtime tap count -> the compile-time LeastSquares<N> (N <= 32).
template <std::size_t N = 1>
double fit_dispatch(std::size_t n, const std::vector<double>& xr, const std::vector<double>& v, int n1,
                    std::size_t k1, std::size_t kl, bool eq16, std::vector<double>* out) {
  if constexpr (N > 32) {
    return -1.0;
  } else {
    if (n == N) return fit_n<N>(xr, v, n1, k1, kl, eq16, out);
    return fit_dispatch<N + 1>(n, xr, v, n1, k1, kl, eq16, out);
  }
}
/// Columns: xr, vhat (one ILC cycle: the reference and the learned signal, any consistent units).
inline FirResult tune_fir(const Table& t, int n1, int n2max, int n2_choice, long k1, long kl) {
  FirResult r;
  const auto& xr = t.col("xr");
  const auto& v = t.col("vhat");
  const std::size_t a = static_cast<std::size_t>(std::max(0L, k1));
  const std::size_t b = kl < 0 ? xr.size() - 1 : std::min(xr.size() - 1, static_cast<std::size_t>(kl));
  if (n1 < 1 || n2max < 0 || n1 + n2max > 32 || b <= a || b - a + 1 < static_cast<std::size_t>(n1 + n2max)) {
    r.error = "need 1 <= n1, n1 + n2max <= 32 and a window with at least n1 + n2max samples";
    return r;
  }
  double best = -1;
  for (int n2 = 0; n2 <= n2max; ++n2) {
    const double s = fit_dispatch(static_cast<std::size_t>(n1 + n2), xr, v, n1, a, b, false, nullptr);
    r.ssd.emplace_back(n2, s);
    if (s >= 0 && (best < 0 || s < best)) {
      best = s;
      r.n2 = n2;
    }
  }
  if (n2_choice >= 0) r.n2 = n2_choice;
  if (fit_dispatch(static_cast<std::size_t>(n1 + r.n2), xr, v, n1, a, b, true, &r.w) < 0)
    r.error = "the fit is ill-conditioned";
  return r;
}

}  // namespace tune
