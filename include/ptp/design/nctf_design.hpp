// SPDX-License-Identifier: MIT
// ptp/design/nctf_design.hpp — the NCTF design procedure of paper 2, Sec. 3.2, as code.
//
//   I   NCT, alpha and K from an open-loop record: the free-deceleration curve (velocity vs
//       distance still to go after the drive is cut) resampled onto a uniform grid, with a
//       chord of slope m near the origin (alpha = m, docs/design_notes.md), and K from a fit of eq. 1,
//       X/U = K alpha_f / (s (s + alpha_f)), to the accelerating part.
//   II  the ultimate proportional gain K_Pu: bisection on a caller-supplied experiment
//       `oscillates(kp)` (the simulated plant, or a logged sweep on a machine).
//   III PI gains by eq. 3, KP = 2 zeta wn / (alpha K), KI = wn^2 / (alpha K), checked against
//       the practical stability condition eq. 5, zeta < K_Pu K alpha / (2 wn) (<=> KP < K_Pu).
//   IV  the notch frequency and the micro-dynamic range from the open-loop step response: the
//       ringing of the nut's deflection (table minus motor-side position), estimated twice
//       (zero crossings and the spectral peak) and cross-checked (estimate_mode).
// Everything is allocation-free and in double (design-time code; it can also run on a target).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>

#include "../core/status.hpp"
#include "../paper2/nct_table.hpp"

namespace ptp::design {

/// I: build the NCT from a free deceleration: n samples of position x[i] and speed v[i] >= 0
/// from the moment the drive is cut until the stop (x monotone toward the stop). Grid step
/// `spacing`; chord slope m (alpha) near the origin: f(d) = min(m d, curve(d)).
template <std::size_t M>
Status build_nct(const double* x, const double* v, std::size_t n, double spacing, double m,
                 NctTableParams<M>& out) noexcept {
  if (n < 2 || !(spacing > 0.0) || !(m > 0.0) || !std::isfinite(spacing) || !std::isfinite(m))
    return Status::invalid_parameter;
  const double stop = x[n - 1];
  const double dir = x[0] <= stop ? 1.0 : -1.0;  // direction of travel
  NctTableParams<M> p;
  p.spacing = spacing;
  p.alpha = m;
  p.rate[0] = 0.0;
  double prev = 0.0;
  for (std::size_t i = 1; i < M; ++i) {
    const double g = spacing * static_cast<double>(i);
    // the curve at distance g: walk back from the stop (distance grows with the index going down)
    double c = std::fabs(v[0]);
    for (std::size_t k = n - 1; k > 0; --k) {
      const double d1 = dir * (stop - x[k]), d0 = dir * (stop - x[k - 1]);
      if (!std::isfinite(d0) || !std::isfinite(d1) || !std::isfinite(v[k]) || !std::isfinite(v[k - 1]))
        return Status::not_finite;
      if (g >= d1 && g <= d0) {
        const double w = d0 > d1 ? (g - d1) / (d0 - d1) : 0.0;
        c = std::fabs(v[k]) + w * (std::fabs(v[k - 1]) - std::fabs(v[k]));
        break;
      }
    }
    double f = m * g < c ? m * g : c;
    if (f < prev) f = prev;  // keep it monotone
    p.rate[i] = f;
    prev = f;
  }
  const Status s = p.validate();
  if (is_ok(s)) out = p;
  return s;
}

/// Slice the free deceleration out of an open-loop record: from the first sample after
/// `cut_index` until the speed first reaches zero (or the record ends). Returns the count.
[[nodiscard]] inline std::size_t free_deceleration(const double* v, std::size_t n, std::size_t cut_index,
                                                   std::size_t& first) noexcept {
  first = cut_index;
  std::size_t k = cut_index;
  while (k < n && v[k] != 0.0 && (v[k] > 0.0) == (v[cut_index] > 0.0)) ++k;
  return k > cut_index ? k - cut_index : 0;
}

struct FirstOrderFit {
  double K{0.0};      ///< steady rate per unit input
  double alpha{0.0};  ///< pole, 1/time
  double residual{0.0};
  Status status{Status::not_ready};
};
/// I: fit eq. 1's velocity step response v(t) = K u (1 - exp(-alpha t)) to n samples at period
/// T after a step of size u (golden-section search on alpha, K in closed form).
[[nodiscard]] inline FirstOrderFit fit_first_order(const double* v, std::size_t n, double T,
                                                   double u) noexcept {
  FirstOrderFit r;
  if (n < 3 || !(T > 0.0) || u == 0.0) {
    r.status = Status::invalid_parameter;
    return r;
  }
  const auto cost = [&](double a, double& K) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double phi = u * (1.0 - std::exp(-a * T * static_cast<double>(i)));
      num += phi * v[i];
      den += phi * phi;
    }
    K = den > 0 ? num / den : 0.0;
    double c = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = v[i] - K * u * (1.0 - std::exp(-a * T * static_cast<double>(i)));
      c += d * d;
    }
    return c;
  };
  double lo = std::log(1e-3 / (T * static_cast<double>(n))), hi = std::log(10.0 / T);  // search log(alpha)
  const double g = 0.6180339887498949;
  double K = 0;
  for (int it = 0; it < 200; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (cost(std::exp(a), K) < cost(std::exp(b), K))
      hi = b;
    else
      lo = a;
  }
  r.alpha = std::exp(0.5 * (lo + hi));
  r.residual = cost(r.alpha, r.K);
  r.status = std::isfinite(r.K) && r.K != 0.0 ? Status::ok : Status::ill_conditioned;
  return r;
}

/// II: the ultimate proportional gain by bisection between kp_lo (stable) and kp_hi
/// (oscillating); `oscillates(kp)` runs the experiment. `iterations` halvings.
template <class Experiment>
[[nodiscard]] double ultimate_gain(Experiment&& oscillates, double kp_lo, double kp_hi, int iterations = 30) {
  for (int i = 0; i < iterations; ++i) {
    const double mid = std::sqrt(kp_lo * kp_hi);  // geometric: gains span decades
    if (oscillates(mid))
      kp_hi = mid;
    else
      kp_lo = mid;
  }
  return std::sqrt(kp_lo * kp_hi);
}

struct PiGains {
  double kp{0.0}, ki{0.0}, zeta{0.0}, wn{0.0};
  Status status{Status::not_ready};
};
/// III: eq. 3 for given zeta and wn, with the eq. 5 check (warn_convergence_bound-like:
/// inconsistent when eq. 5 fails).
[[nodiscard]] inline PiGains pi_gains(double K, double alpha, double zeta, double wn, double kpu) noexcept {
  PiGains g{2.0 * zeta * wn / (alpha * K), wn * wn / (alpha * K), zeta, wn, Status::ok};
  if (!(K > 0.0) || !(alpha > 0.0) || !(zeta > 0.0) || !(wn > 0.0))
    g.status = Status::invalid_parameter;
  else if (!(zeta < kpu * K * alpha / (2.0 * wn)))
    g.status = Status::inconsistent;  // eq. 5
  return g;
}
/// III: pick KP = K_Pu / margin (eq. 5 with margin), then wn from eq. 3a for the chosen zeta,
/// and KI from eq. 3b.
[[nodiscard]] inline PiGains pi_gains_from_kpu(double K, double alpha, double zeta, double kpu,
                                               double margin) noexcept {
  if (!(margin > 1.0) || !(kpu > 0.0)) return {0, 0, zeta, 0, Status::invalid_parameter};
  const double kp = kpu / margin;
  const double wn = kp * alpha * K / (2.0 * zeta);
  return pi_gains(K, alpha, zeta, wn, kpu);
}

namespace detail {
/// Upward zero crossings of value(k) for k in [from, to), each armed by a swing below -h (noise
/// cannot count); the first and last crossing times in samples (interpolated). The frequency is
/// fs (crossings - 1) / (last - first).
struct Crossings {
  std::size_t count{0};
  double first{-1.0}, last{-1.0};
};
template <class F>
[[nodiscard]] Crossings upward_crossings(F&& value, std::size_t from, std::size_t to, double h) noexcept {
  Crossings c;
  double prev = value(from);
  bool armed = false;
  for (std::size_t k = from + 1; k < to; ++k) {
    const double d = value(k);
    if (d < -h) armed = true;
    if (armed && prev < 0.0 && d >= 0.0) {
      const double t = static_cast<double>(k) - d / (d - prev);
      if (c.first < 0.0) c.first = t;
      c.last = t;
      ++c.count;
      armed = false;
    }
    prev = d;
  }
  return c;
}
}  // namespace detail

struct Vibration {
  double freq_hz{0.0};    ///< dominant ringing frequency
  double amplitude{0.0};  ///< largest half-swing about the local mean
  Status status{Status::not_ready};
};
/// IV: the ringing of a signal (e.g. the second difference of the laser position, or the
/// laser minus the motor-side position) over n samples at rate fs: deviation from a moving mean
/// of 2 window + 1 samples (about one period), then zero crossings with hysteresis (a crossing
/// counts only after the deviation went below -30 % of its peak since the last one), so sensor
/// quantisation cannot add crossings.
[[nodiscard]] inline Vibration vibration(const double* s, std::size_t n, double fs,
                                         std::size_t window) noexcept {
  Vibration r;
  if (n < 4 * window || window < 2 || !(fs > 0.0)) {
    r.status = Status::invalid_parameter;
    return r;
  }
  const auto dev = [&](std::size_t k) {
    double mean = 0;
    for (std::size_t j = k - window; j <= k + window; ++j) mean += s[j];
    return s[k] - mean / static_cast<double>(2 * window + 1);
  };
  double amp = 0;
  for (std::size_t k = window; k + window < n; ++k) amp = std::fabs(dev(k)) > amp ? std::fabs(dev(k)) : amp;
  const detail::Crossings c = detail::upward_crossings(dev, window, n - window, 0.3 * amp);
  const std::size_t crossings = c.count;
  const double first = c.first, last = c.last;
  if (crossings < 3 || !(amp > 0.0)) {
    r.status = Status::not_ready;
    return r;
  }
  r.freq_hz = fs * static_cast<double>(crossings - 1) / (last - first);
  r.amplitude = amp;
  r.status = Status::ok;
  return r;
}

/// IV, robust: the frequency and amplitude of one lightly damped mode in a record, estimated
/// twice and cross-checked. Meant for the nut's deflection after an open-loop current step (the
/// laser minus the motor-side position, in which the accelerating trend is small and smooth,
/// unlike the position itself, whose second difference leaves only a few counts of ringing).
///   1. a least-squares cubic over the record removes the slow trend (the static deflection M a / Kn
///      that decays as the axis speeds up); a cubic, not a moving mean, because a moving mean is a
///      high-pass that pulls the frequency up;
///   2. zero crossings of the residual with hysteresis (crossings_hz);
///   3. the peak of the residual's Hann-windowed spectrum between f_min and f_max, first on a grid
///      of a quarter bin, then refined by golden-section search (spectral_hz);
///   4. they must agree within `agree` (relative): then status ok, freq_hz = the spectral one, and
///      confidence = 1 - |difference| / (agree * freq) in [0, 1]. When they disagree, or a
///      method finds nothing, status is inconsistent (or not_ready) and freq_hz is 0: no notch
///      is better than a notch at the wrong frequency.
/// amplitude: the largest |residual|: the step's elastic swing (its onset and first half-swing). O(n)
/// memory-free passes; the spectral search costs about 8 n (f_max - f_min) / (fs / n) multiply-adds.
struct ModeEstimate {
  double freq_hz{0.0}, amplitude{0.0}, confidence{0.0};
  double crossings_hz{0.0}, spectral_hz{0.0};
  Status status{Status::not_ready};
};
[[nodiscard]] inline ModeEstimate estimate_mode(const double* s, std::size_t n, double fs, double f_min,
                                                double f_max, double agree = 0.03) noexcept {
  ModeEstimate r;
  if (s == nullptr || n < 32 || !(fs > 0.0) || !(f_min > 0.0) || !(f_max > f_min) || !(f_max <= 0.5 * fs) ||
      !(agree > 0.0)) {
    r.status = Status::invalid_parameter;
    return r;
  }
  // 1. cubic trend on t in [-1, 1]: normal equations of the 4 monomials, solved by elimination
  const auto t_of = [&](std::size_t k) {
    return 2.0 * static_cast<double>(k) / static_cast<double>(n - 1) - 1.0;
  };
  std::array<std::array<double, 5>, 4> a{};
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(s[k])) {
      r.status = Status::not_finite;
      return r;
    }
    const double t = t_of(k);
    const std::array<double, 4> p{1.0, t, t * t, t * t * t};
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = 0; j < 4; ++j) a[i][j] += p[i] * p[j];
      a[i][4] += p[i] * s[k];
    }
  }
  for (std::size_t c = 0; c < 4; ++c) {
    for (std::size_t i = c + 1; i < 4; ++i) {
      const double f = a[i][c] / a[c][c];
      for (std::size_t j = c; j < 5; ++j) a[i][j] -= f * a[c][j];
    }
  }
  std::array<double, 4> coef{};
  for (std::size_t ii = 0; ii < 4; ++ii) {
    const std::size_t i = 3 - ii;
    double v = a[i][4];
    for (std::size_t j = i + 1; j < 4; ++j) v -= a[i][j] * coef[j];
    coef[i] = v / a[i][i];
  }
  const auto res = [&](std::size_t k) {
    const double t = t_of(k);
    return s[k] - (coef[0] + t * (coef[1] + t * (coef[2] + t * coef[3])));
  };
  double amp = 0.0;
  for (std::size_t k = 0; k < n; ++k) amp = std::fabs(res(k)) > amp ? std::fabs(res(k)) : amp;
  if (!(amp > 0.0)) return r;
  r.amplitude = amp;
  // 2. zero crossings (upward, each armed by a swing below half the residual's RMS: quantisation
  // noise cannot count; the RMS, not the peak, because the step's onset is the peak)
  {
    double ms = 0.0;
    for (std::size_t k = 0; k < n; ++k) ms += res(k) * res(k);
    const double h = 0.5 * std::sqrt(ms / static_cast<double>(n));
    const detail::Crossings c = detail::upward_crossings(res, 0, n, h);
    if (c.count >= 3) r.crossings_hz = fs * static_cast<double>(c.count - 1) / (c.last - c.first);
  }
  // 3. spectral peak of the Hann-windowed residual
  const double two_pi = 6.283185307179586;
  const auto power = [&](double f) {
    double re = 0.0, im = 0.0;
    const double w = two_pi * f / fs;
    for (std::size_t k = 0; k < n; ++k) {
      const double hann = 0.5 - 0.5 * std::cos(two_pi * static_cast<double>(k) / static_cast<double>(n - 1));
      const double v = hann * res(k);
      re += v * std::cos(w * static_cast<double>(k));
      im -= v * std::sin(w * static_cast<double>(k));
    }
    return re * re + im * im;
  };
  const double step = 0.25 * fs / static_cast<double>(n);
  double best_f = f_min, best_p = -1.0;
  // a grid that the golden section below refines: its exact points do not matter
  for (double f = f_min; f <= f_max; f += step) {  // NOLINT(cert-flp30-c)
    const double p = power(f);
    if (p > best_p) {
      best_p = p;
      best_f = f;
    }
  }
  double lo = best_f - step > f_min ? best_f - step : f_min,
         hi = best_f + step < f_max ? best_f + step : f_max;
  const double g = 0.6180339887498949;
  double c1 = hi - g * (hi - lo), c2 = lo + g * (hi - lo), p1 = power(c1), p2 = power(c2);
  for (int i = 0; i < 40 && hi - lo > 1e-4; ++i) {
    if (p1 > p2) {
      hi = c2;
      c2 = c1;
      p2 = p1;
      c1 = hi - g * (hi - lo);
      p1 = power(c1);
    } else {
      lo = c1;
      c1 = c2;
      p1 = p2;
      c2 = lo + g * (hi - lo);
      p2 = power(c2);
    }
  }
  const double fs_peak = 0.5 * (lo + hi);
  // a peak on the search band's edge is not a mode inside it
  if (fs_peak > f_min + step && fs_peak < f_max - step) r.spectral_hz = fs_peak;
  // 4. cross-check
  if (!(r.crossings_hz > 0.0) || !(r.spectral_hz > 0.0)) return r;  // not_ready: no ringing found
  const double diff = std::fabs(r.crossings_hz - r.spectral_hz) / r.spectral_hz;
  if (diff > agree) {
    r.status = Status::inconsistent;
    return r;
  }
  r.freq_hz = r.spectral_hz;
  r.confidence = 1.0 - diff / agree;
  r.status = Status::ok;
  return r;
}

// --- the procedure: steps I and IV on a record, the one place their choices are made --------------
// Used by ptp_paper2's design (the simulated record), ptp_tune nct (a logged one) and the examples.

/// The procedure's own choices, named once.
struct NctfProcedure {
  /// The NCT grid spans the free deceleration's distance and this much more (the last point's
  /// rate is the record's top speed).
  static constexpr double nct_span_margin = 1.02;
  /// Fewer samples of free deceleration than this is no record of one.
  static constexpr std::size_t min_deceleration_samples = 10;
  /// IV: the nut's deflection over this long after the step's onset (its elastic swing and ringing).
  static constexpr double mode_window_ms = 60.0;
  /// IV: the mode is searched from this frequency to mode_f_max_fraction of the sample rate.
  static constexpr double mode_f_min_hz = 50.0;
  static constexpr double mode_f_max_fraction = 0.45;
  /// IV: d_micro, the micro-dynamic range, is this times the step's elastic swing.
  static constexpr double d_micro_per_swing = 2.0;
  /// IV: a swing of more than this many sensor counts is a mode the step shows: if none is
  /// estimated, the step fails, where "no notch" would be a silent miss.
  static constexpr double mode_shown_counts = 20.0;
};

/// Step I's result.
template <std::size_t M>
struct NctFromStep {
  Status status{Status::not_ready};  ///< ok, or the reason (`why`) it failed
  const char* why{""};
  NctTableParams<M> nct{};
  double K{0.0};          ///< eq. 1: steady rate per unit current (the record's units)
  double alpha_fit{0.0};  ///< eq. 1's fitted pole, 1/ms
  double top_speed{0.0};  ///< the NCT's last rate: the fastest reference rate it can follow
};
/// I: from an open-loop record sampled every period_ms: x[k] (position, pos) and v[k] (rate,
/// pos/ms), the drive at `current` from sample `on` and cut at sample `cut` (on < cut <= n). The NCT
/// from the free deceleration after the cut with chord slope `chord_per_ms` (alpha), and K from
/// eq. 1 fitted to the driven part.
template <std::size_t M>
[[nodiscard]] NctFromStep<M> nct_from_step(const double* x, const double* v, std::size_t n, std::size_t on,
                                           std::size_t cut, double period_ms, double current,
                                           double chord_per_ms) noexcept {
  NctFromStep<M> r;
  if (x == nullptr || v == nullptr || !(on < cut) || cut > n || !(period_ms > 0.0) || current == 0.0) {
    r.status = Status::invalid_parameter;
    r.why = "the record: the drive on at one sample and cut at a later one, a period > 0, a current != 0";
    return r;
  }
  std::size_t first = 0;
  const std::size_t nd = free_deceleration(v, n, cut, first);
  if (nd < NctfProcedure::min_deceleration_samples) {
    r.status = Status::not_ready;
    r.why = "no free deceleration after the drive was cut";
    return r;
  }
  const double span = std::fabs(x[first + nd - 1] - x[first]);
  r.status =
      build_nct<M>(x + first, v + first, nd,
                   span / static_cast<double>(M - 1) * NctfProcedure::nct_span_margin, chord_per_ms, r.nct);
  if (is_error(r.status)) {
    r.why = "the NCT could not be built from the free deceleration";
    return r;
  }
  r.top_speed = r.nct.rate[M - 1];
  const FirstOrderFit fit = fit_first_order(v + on + 1, cut - on - 1, period_ms, current);
  r.K = fit.K;
  r.alpha_fit = fit.alpha;
  if (!(r.K > 0.0)) {
    r.status = Status::ill_conditioned;
    r.why = "the eq. 1 fit gave no K > 0";
  }
  return r;
}

/// Step IV's result.
struct NutModeFromStep {
  Status status{Status::not_ready};  ///< ok (a mode, or none shown: notch_hz 0), or why it failed
  const char* why{""};
  ModeEstimate mode{};
  double notch_hz{0.0};      ///< 0: no mode in the step (no notch)
  double d_micro{0.0};       ///< the micro-dynamic range, the deflection's unit
  double swing_counts{0.0};  ///< the deflection's swing in sensor counts
};
/// IV: the nut mode from the deflection (table minus motor side) after an open-loop step's
/// onset, n samples at sample_rate_hz (at most the first mode_window_ms are used), with the
/// coarser of the two sensors' counts `count` (the deflection's unit). A mode found: notch_hz and
/// d_micro. No swing beyond mode_shown_counts: ok, no notch. A swing but no confirmed mode, or two
/// estimates that disagree: failed (inconsistent or not_ready), never "no notch".
[[nodiscard]] inline NutModeFromStep nut_mode_from_step(const double* deflection, std::size_t n,
                                                        double sample_rate_hz, double count) noexcept {
  NutModeFromStep r;
  if (!(sample_rate_hz > 0.0) || !(sample_rate_hz <= 1e7)) {
    r.status = Status::invalid_parameter;
    r.why = "the deflection record: at least 32 finite samples, a sample rate > 0";
    return r;
  }
  const auto window =
      static_cast<std::size_t>(std::lround(NctfProcedure::mode_window_ms * 1e-3 * sample_rate_hz));
  r.mode = estimate_mode(deflection, n < window ? n : window, sample_rate_hz, NctfProcedure::mode_f_min_hz,
                         NctfProcedure::mode_f_max_fraction * sample_rate_hz);
  r.swing_counts = count > 0.0 ? r.mode.amplitude / count : 0.0;
  if (r.mode.status == Status::invalid_parameter || r.mode.status == Status::not_finite) {
    r.status = r.mode.status;
    r.why = "the deflection record: at least 32 finite samples, a sample rate > 0";
  } else if (r.mode.status == Status::inconsistent) {
    r.status = Status::inconsistent;
    r.why = "the nut mode's two estimates disagree";
  } else if (is_ok(r.mode.status)) {
    r.status = Status::ok;
    r.notch_hz = r.mode.freq_hz;
    r.d_micro = NctfProcedure::d_micro_per_swing * r.mode.amplitude;
  } else if (r.swing_counts > NctfProcedure::mode_shown_counts) {
    r.status = Status::not_ready;
    r.why = "the step's deflection swings, a mode, yet none was estimated";
  } else {
    r.status = Status::ok;  // no mode in the step: no notch (the paper designs one only for a vibration)
  }
  return r;
}

}  // namespace ptp::design
