// SPDX-License-Identifier: MIT
// ptp/design/ilc_design.hpp — convergence of the look-ahead A-type ILC (paper 1, eqs. 8-12).
//
// From FRF points of the position plant G (velocity command -> position; measured or from a
// model, see ptp/sim/frf.hpp), with Kp, k and tau:
//   per-cycle factor  G^ = (1 + (Kp - k e^{j w tau}) G) / (1 + Kp G)                 (eq. 8a)
//   exact condition   k|G| < 2 Kp |G| cos(tau w) + 2 cos(tau w + angle G)          (eq. 9)
//   model-free        k < 2 Kp cos(tau w), valid only where Kp |G| >> 1            (eq. 10)
//   fastest k         k|G| = Kp |G| cos(tau w) + cos(tau w + angle G)             (eq. 11)
//   model-free        k = Kp cos(tau w)                                             (eq. 12)
// With a zero-phase learning band Q(w) (real, 0..1) the per-cycle factor is
//   F = 1 - Q (1 - G^)     (the update k Q e^{j w tau} E passes G / (1 + Kp G))
// so learning converges where |F| < 1 and stalls (F -> 1) where Q -> 0. docs/design_notes.md: on a faithful
// plant Kp|G| = 1 near 44 Hz, so eq. 10's bound is not the real limit: use the exact factor.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <span>

#include "../core/status.hpp"
#include "../paper1/ilc.hpp"

namespace ptp::design {

struct FrfPoint {
  double freq_hz{0.0};
  double magnitude{0.0};  ///< |G(j w)|
  double phase_rad{0.0};  ///< angle G(j w)
  [[nodiscard]] std::complex<double> value() const noexcept { return std::polar(magnitude, phase_rad); }
  [[nodiscard]] double omega() const noexcept { return 6.283185307179586 * freq_hz; }
};

/// |G^(j w)| of eq. 8a.
[[nodiscard]] inline double ilc_factor(const FrfPoint& g, double kp, double k, double tau_s) noexcept {
  const std::complex<double> G = g.value();
  const std::complex<double> la = std::polar(1.0, g.omega() * tau_s);
  return std::abs((1.0 + (kp - k * la) * G) / (1.0 + kp * G));
}
/// |1 - Q (1 - G^)| with a zero-phase band gain q in [0, 1].
[[nodiscard]] inline double ilc_factor_filtered(const FrfPoint& g, double kp, double k, double tau_s,
                                                double q) noexcept {
  const std::complex<double> G = g.value();
  const std::complex<double> la = std::polar(1.0, g.omega() * tau_s);
  const std::complex<double> gh = (1.0 + (kp - k * la) * G) / (1.0 + kp * G);
  return std::abs(1.0 - q * (1.0 - gh));
}
/// eq. 9 (true: converges at this frequency).
[[nodiscard]] inline bool ilc_converges(const FrfPoint& g, double kp, double k, double tau_s) noexcept {
  const double wt = g.omega() * tau_s;
  return k * g.magnitude < 2.0 * kp * g.magnitude * std::cos(wt) + 2.0 * std::cos(wt + g.phase_rad);
}
/// eq. 10 bound on k (model-free).
[[nodiscard]] inline double learning_gain_bound(double freq_hz, double kp, double tau_s) noexcept {
  return 2.0 * kp * std::cos(6.283185307179586 * freq_hz * tau_s);
}
/// eq. 11: the k of fastest convergence at this frequency.
[[nodiscard]] inline double optimal_learning_gain(const FrfPoint& g, double kp, double tau_s) noexcept {
  const double wt = g.omega() * tau_s;
  return kp * std::cos(wt) + std::cos(wt + g.phase_rad) / g.magnitude;
}
/// eq. 12 (model-free).
[[nodiscard]] inline double optimal_learning_gain_at(double freq_hz, double kp, double tau_s) noexcept {
  return kp * std::cos(6.283185307179586 * freq_hz * tau_s);
}
/// The learning band eq. 10 implies: the lowest frequency where k < 2 Kp cos(w tau) fails.
[[nodiscard]] inline double learning_band_model_free(double kp, double k, double tau_s) noexcept {
  if (!(tau_s > 0.0)) return k < 2.0 * kp ? INFINITY : 0.0;
  const double c = k / (2.0 * kp);
  if (c >= 1.0) return 0.0;
  return std::acos(c) / (6.283185307179586 * tau_s);
}
/// Parameter check for Ilc + PControl (Status-returning): invalid_parameter for k <= 0 or
/// Kp <= 0; warn_convergence_bound when the model-free eq. 10, k < 2 Kp cos(w tau), fails
/// somewhere below the learning band (it may still converge: eq. 10 only holds where
/// Kp |G| >> 1 — check eq. 9 on FRF points); ok otherwise.
[[nodiscard]] inline Status check_learning_gain(double kp, double k, double tau_s, double band_hz) noexcept {
  if (!(kp > 0.0) || !(k > 0.0) || !(tau_s >= 0.0) || !(band_hz > 0.0)) return Status::invalid_parameter;
  return learning_band_model_free(kp, k, tau_s) < band_hz ? Status::warn_convergence_bound : Status::ok;
}

/// The exact learning band: the first FRF point (sorted by frequency) where eq. 9 fails;
/// +inf when it holds at every point.
[[nodiscard]] inline double learning_band_exact(std::span<const FrfPoint> frf, double kp, double k,
                                                double tau_s) noexcept {
  for (const FrfPoint& g : frf)
    if (!ilc_converges(g, kp, k, tau_s)) return g.freq_hz;
  return INFINITY;
}
/// Largest per-cycle factor over the FRF points with band gain q(f) (callable double -> double).
template <class Band>
[[nodiscard]] double worst_factor(std::span<const FrfPoint> frf, double kp, double k, double tau_s,
                                  Band q) noexcept {
  double w = 0.0;
  for (const FrfPoint& g : frf) {
    const double f = ilc_factor_filtered(g, kp, k, tau_s, q(g.freq_hz));
    w = f > w ? f : w;
  }
  return w;
}
/// Magnitude of the zero-phase (forward-backward) Butterworth band of order 2S at f:
/// |H|^2 = 1 / (1 + (f / fc)^(4S)) — the analogue prototype (pre-warping keeps the cut-off).
[[nodiscard]] inline double zero_phase_gain(double f, double fc, std::size_t sections) noexcept {
  if (!(fc > 0.0)) return 1.0;
  return 1.0 / (1.0 + std::pow(f / fc, 4.0 * static_cast<double>(sections)));
}

// --- choosing k, tau and the band from a measured FRF ----------------------------------------
//
// eqs. 9-12 say where learning converges; they do not say which design learns a given move
// fastest. choose_ilc predicts, from the FRF alone, the error of the P + ILC loop after n cycles
// of one move and picks the (k, tau, band, band sections) with the smallest predicted error,
// among the designs whose exact per-cycle factor |F| stays below a bound at every measured
// frequency:
//   E_0 = S R,  S = 1 / (1 + Kp G)         the P-only error of the move r (cycle 1)
//   E_n = F^n E_0,  F = 1 - Q (1 - G^)     after n learning cycles (G^: eq. 8a)
// evaluated on the DFT of the cycle, zero-padded to twice its length (the cycle starts and ends
// at rest, so the wrap-around is small). Between FRF points G is interpolated linearly; below
// the lowest point the plant is taken as an integrator (G ~ 1/f: position from a velocity
// command). The prediction is linear: friction, quantisation and noise are not in it, so the
// chosen design is to be checked on the machine (or its simulation) over the cycles.
//
// A learning filter (IlcSearchParams::learning_taps > 1) where eq. 4 cannot meet the targets: the
// update k e(t + tau) becomes L e with L = sum_i l_i z^(tau - i), i < M <= tau + 1, fitted by least
// squares to alpha / P over the band (P = G / (1 + Kp G), what the update passes to the error), so
//   F = 1 - Q L P ~ 1 - alpha Q
// learns every frequency of the band at the same rate where one look-ahead matches the loop's
// phase only near one frequency (a model-inverse learning filter, Bristow, Tharayil and Alleyne,
// IEEE Control Systems 2006). The Ilc takes it as k = sum l_i and the shape l / k
// (IlcParams::learning_shape). Only used when the best eq. 4 design misses the targets, and then
// the first filter (fewest taps, lowest alpha, narrowest band) predicted within a quarter of them.

/// The search grid and the scoring of choose_ilc. The tolerances are in the FRF's position unit.
struct IlcSearchParams {
  double k_ratio_min{0.25};  ///< smallest k / Kp tried
  double k_ratio_max{1.5};   ///< largest k / Kp tried
  // The default grid: k / Kp in steps of 0.125, tau 0 .. 12 ms, 19 band edges (10 per
  // decade). A grid half as fine (6 k, 10 edges) missed the design that learns on paper 1's stage
  // with mass x1.5 (targets from cycle 18 instead of not within 40 cycles). About 0.35 s per
  // band section count tried.
  std::size_t k_steps{11};       ///< k / Kp values, evenly spaced
  double tau_max_s{0.012};       ///< look-ahead tau = 0 .. this, in whole samples of the period
  double cutoff_min_hz{25.0};    ///< lowest band edge tried
  double cutoff_max_hz{250.0};   ///< highest band edge tried (capped below Nyquist)
  std::size_t cutoff_steps{19};  ///< band edges, geometrically spaced
  /// band sections tried, min_sections .. max_sections, at most 4 (the chosen count is
  /// IlcChoice::sections: the Ilc's FilterSections). On paper 1's stage with mass x1.5 (Kp 200)
  /// two sections meet the targets at cycle 14 where one needs 18; the nominal stage keeps one.
  std::size_t min_sections{1};
  std::size_t max_sections{2};
  unsigned cycles{10};  ///< the cycle whose predicted error is scored
  /// largest |F| allowed at any FRF point: the growth per cycle of whatever the move does not
  /// excite (noise, other moves). 1.0025^300 ~ 2: at most a doubling over 300 cycles. On paper
  /// 1's stage a design at 1.018 met the targets 10 cycles sooner and grew to 143 um by cycle 300.
  double max_factor{1.0025};
  double move_tolerance{40.0};    ///< error allowed before settle_from (paper 1: 20 um in counts)
  double settle_tolerance{10.0};  ///< error allowed from settle_from on (paper 1: 5 um in counts)
  /// The learning filter's largest tap count (the Ilc's LearningTaps); 1: eq. 4 only. Filters of
  /// 2, 4, 8 ... up to this many taps are tried when eq. 4's best misses the targets.
  std::size_t learning_taps{1};
  /// The learning window (IlcChoice::window_samples, IlcParams::window_samples): learn from the
  /// cycle's start to this long after settle_from; 0 = the whole cycle (the paper's law). For a
  /// point-to-point move, the drive's tail after it (paper 1: three time constants of the drive's
  /// integral corner, 3 / kvi = 60 ms, the tail decayed to 5 %): beyond it the P loop holds the
  /// axis and the error is friction's stick, which does not repeat. Not part of the prediction:
  /// that is the whole cycle's.
  double learn_after_s{0.0};

  [[nodiscard]] constexpr Status validate() const noexcept {
    const bool ok = k_ratio_min > 0.0 && k_ratio_max >= k_ratio_min && k_steps >= 1 && cutoff_min_hz > 0.0 &&
                    cutoff_max_hz >= cutoff_min_hz && cutoff_steps >= 1 && min_sections >= 1 &&
                    max_sections >= min_sections && max_sections <= 4 && cycles >= 1 && max_factor >= 1.0 &&
                    move_tolerance > 0.0 && settle_tolerance > 0.0 && tau_max_s >= 0.0 && tau_max_s <= 1.0 &&
                    learning_taps >= 1 && learning_taps <= IlcParams::max_learning_taps &&
                    learn_after_s >= 0.0 && learn_after_s <= 1e3;
    return ok ? Status::ok : Status::invalid_parameter;
  }
};

/// The chosen design and what the FRF predicts for it.
struct IlcChoice {
  /// ok; warn_targets_missed: the best design's predicted error after `cycles` cycles misses a
  /// tolerance (score > 1: a warning, the design is usable, but it will not meet the targets on
  /// this FRF; raise Kp or shorten the cycle); invalid_parameter; diverging: no candidate met
  /// max_factor
  Status status{Status::not_ready};
  double k{0.0};        ///< learning gain, in the units of Kp
  double k_ratio{0.0};  ///< k / Kp
  std::size_t tau_samples{0};
  double cutoff_hz{0.0};
  std::size_t sections{0};      ///< the band's Butterworth sections: Ilc<T, N, sections>
  double worst_factor{0.0};     ///< largest |F| over the FRF points, with the band
  double worst_factor_hz{0.0};  ///< where it is
  double p_only_max{0.0};       ///< predicted max |e| of cycle 1 (P only)
  double move_max{0.0};         ///< predicted max |e| before settle_from after `cycles` cycles
  double settle_max{0.0};       ///< the same from settle_from on
  double score{0.0};            ///< max(move_max / move_tolerance, settle_max / settle_tolerance)
  std::size_t candidates{0};    ///< designs that met max_factor
  /// The learning filter (IlcParams::learning_shape: the Ilc needs LearningTaps >= taps); taps 1
  /// with shape {1}: eq. 4. alpha: the fraction of the error its fit learns per cycle.
  std::size_t taps{1};
  std::array<double, IlcParams::max_learning_taps> shape{1.0};
  double alpha{0.0};
  /// The P loop's gain margin on the FRF (1 / |Kp G| where Kp G crosses the negative real axis;
  /// infinite when it never does). Below 1 the loop itself is unstable: no ILC design is chosen
  /// (status inconsistent), since the linear prediction assumes a stable loop.
  double gain_margin{INFINITY};
  double gain_margin_hz{0.0};  ///< where
  /// IlcParams::window_samples: ilc_window_samples(settle_from, IlcSearchParams::learn_after_s).
  std::size_t window_samples{0};
};

/// The learning window (IlcParams::window_samples) of a cycle of cycle_samples whose move settles
/// at sample settle_from: learning stops learn_after_s after it. 0 (the whole cycle) when
/// learn_after_s is 0 or the window reaches the cycle's end.
[[nodiscard]] inline std::size_t ilc_window_samples(std::size_t settle_from, double learn_after_s,
                                                    double period_s, std::size_t cycle_samples) noexcept {
  if (!(learn_after_s > 0.0) || !(period_s > 0.0)) return 0;
  const double w = static_cast<double>(settle_from) + std::round(learn_after_s / period_s);
  return w < static_cast<double>(cycle_samples) ? static_cast<std::size_t>(w) : 0;
}

/// A loop's gain margin and where it is.
struct GainMargin {
  double value{INFINITY};  ///< the factor on the gain that puts the loop at its stability limit
  double freq_hz{0.0};     ///< where Kp G crosses the negative real axis (0: nowhere)
};
/// The P loop's gain margin on FRF points sorted by frequency: the smallest 1 / |Kp G| where
/// Kp G crosses the negative real axis (interpolated between two points), with its frequency.
[[nodiscard]] inline GainMargin p_loop_gain_margin(std::span<const FrfPoint> frf, double kp) noexcept {
  GainMargin m;
  for (std::size_t i = 1; i < frf.size(); ++i) {
    const std::complex<double> a = kp * frf[i - 1].value(), b = kp * frf[i].value();
    if ((a.imag() < 0.0) == (b.imag() < 0.0)) continue;
    const double w = a.imag() / (a.imag() - b.imag());  // where the imaginary part is 0
    const std::complex<double> c = a + w * (b - a);
    if (!(c.real() < 0.0)) continue;
    if (1.0 / std::abs(c) < m.value)
      m = {1.0 / std::abs(c), frf[i - 1].freq_hz + w * (frf[i].freq_hz - frf[i - 1].freq_hz)};
  }
  return m;
}

/// The learning filter's response at w T (rad per sample): sum_i shape[i] e^{j w T (tau - i)}.
[[nodiscard]] inline std::complex<double> learning_response(const IlcChoice& d, double w_t) noexcept {
  std::complex<double> l{};
  for (std::size_t i = 0; i < d.taps; ++i)
    l += d.shape[i] * std::polar(1.0, w_t * (static_cast<double>(d.tau_samples) - static_cast<double>(i)));
  return l;
}
/// |1 - Q k L P| of a design at an FRF point (eq. 8a's factor with the band and the filter).
[[nodiscard]] inline double design_factor(const IlcChoice& d, const FrfPoint& g, double kp, double period_s,
                                          double q) noexcept {
  const std::complex<double> G = g.value();
  return std::abs(1.0 - q * d.k * learning_response(d, g.omega() * period_s) * G / (1.0 + kp * G));
}
/// The learning filter of `taps` taps ending at look-ahead tau (taps <= tau + 1) fitted to alpha / P
/// over the FRF points up to f_fit (least squares, a 1e-9 relative ridge): k and shape into d.
/// ill_conditioned when the fit fails or its DC gain k = sum l_i is not positive.
[[nodiscard]] inline Status fit_learning_filter(std::span<const FrfPoint> frf, double kp, double period_s,
                                                std::size_t tau, std::size_t taps, double alpha, double f_fit,
                                                IlcChoice& d) noexcept {
  constexpr std::size_t M = IlcParams::max_learning_taps;
  if (taps < 1 || taps > M || taps > tau + 1 || !(alpha > 0.0) || !(f_fit > 0.0))
    return Status::invalid_parameter;
  std::array<double, M * M> a{};
  std::array<double, M> b{};
  for (const FrfPoint& g : frf) {
    if (g.freq_hz > f_fit) break;
    const std::complex<double> G = g.value(), P = G / (1.0 + kp * G);
    std::array<std::complex<double>, M> row{};
    for (std::size_t i = 0; i < taps; ++i)
      row[i] =
          P * std::polar(1.0, g.omega() * period_s * (static_cast<double>(tau) - static_cast<double>(i)));
    for (std::size_t i = 0; i < taps; ++i) {
      for (std::size_t j = 0; j < taps; ++j) a[i * M + j] += (std::conj(row[i]) * row[j]).real();
      b[i] += (std::conj(row[i]) * alpha).real();
    }
  }
  double trace = 0.0;
  for (std::size_t i = 0; i < taps; ++i) trace += a[i * M + i];
  if (!(trace > 0.0)) return Status::ill_conditioned;
  for (std::size_t i = 0; i < taps; ++i) a[i * M + i] += 1e-9 * trace / static_cast<double>(taps);
  for (std::size_t c = 0; c < taps; ++c) {  // Gauss without pivoting: the matrix is positive definite
    if (!(a[c * M + c] > 0.0)) return Status::ill_conditioned;
    for (std::size_t r = c + 1; r < taps; ++r) {
      const double f = a[r * M + c] / a[c * M + c];
      for (std::size_t j = c; j < taps; ++j) a[r * M + j] -= f * a[c * M + j];
      b[r] -= f * b[c];
    }
  }
  std::array<double, M> l{};
  for (std::size_t c = taps; c-- > 0;) {
    double v = b[c];
    for (std::size_t j = c + 1; j < taps; ++j) v -= a[c * M + j] * l[j];
    l[c] = v / a[c * M + c];
  }
  double k = 0.0;
  for (std::size_t i = 0; i < taps; ++i) k += l[i];
  if (!(k > 0.0) || !std::isfinite(k)) return Status::ill_conditioned;
  d.k = k;
  d.tau_samples = tau;
  d.taps = taps;
  d.alpha = alpha;
  d.shape.fill(0.0);
  for (std::size_t i = 0; i < taps; ++i) d.shape[i] = l[i] / k;
  return Status::ok;
}

namespace detail {
/// G at f from FRF points sorted by frequency (linear interpolation of the complex value; an
/// integrator below the first point; the last point held above the last).
[[nodiscard]] inline std::complex<double> frf_at(std::span<const FrfPoint> frf, double f) noexcept {
  if (f <= frf.front().freq_hz) return frf.front().value() * (frf.front().freq_hz / f);
  for (std::size_t i = 1; i < frf.size(); ++i)
    if (f <= frf[i].freq_hz) {
      const double a = (f - frf[i - 1].freq_hz) / (frf[i].freq_hz - frf[i - 1].freq_hz);
      return frf[i - 1].value() * (1.0 - a) + frf[i].value() * a;
    }
  return frf.back().value();
}
/// FRF points choose_ilc and ilc_model_learned take: two or more, above 0 Hz, sorted, finite.
[[nodiscard]] inline bool usable_frf(std::span<const FrfPoint> frf) noexcept {
  if (frf.size() < 2 || !(frf.front().freq_hz > 0.0)) return false;
  for (std::size_t i = 1; i < frf.size(); ++i)
    if (!(frf[i].freq_hz > frf[i - 1].freq_hz) || !std::isfinite(frf[i].magnitude)) return false;
  return true;
}
/// The linear model of a P + ILC cycle from the FRF, on the DFT of the cycle zero-padded to
/// twice its length L = 2n (bins 0 .. n): the increments of r (zero at both ends of a cycle at
/// rest), their spectrum, and the error's transfer from them, S / (1 - z^-1) (at DC its limit,
/// from the lowest bin). Shared by choose_ilc and ilc_model_learned.
template <std::size_t N>
struct CycleModel {
  using C = std::complex<double>;
  std::size_t n, L;
  double kp, df;
  std::array<C, 2 * N> tw{};
  std::array<C, N + 1> g{}, e0{};  // G at the bins; e_0 = S R, the P-only error
  CycleModel(std::span<const FrfPoint> frf, double kp_, double period_s, const std::array<double, N>& r,
             std::size_t cycle) noexcept
      : n(cycle), L(2 * cycle), kp(kp_), df(1.0 / (2.0 * static_cast<double>(cycle) * period_s)) {
    for (std::size_t j = 0; j < L; ++j)
      tw[j] = std::polar(1.0, -6.283185307179586 * static_cast<double>(j) / static_cast<double>(L));
    std::array<C, N + 1> dr{}, h{};
    for (std::size_t b = 0; b <= n; ++b) {
      C acc{};
      for (std::size_t t = 1; t < n; ++t) acc += (r[t] - r[t - 1]) * tw[(b * t) % L];
      dr[b] = acc;
    }
    for (std::size_t b = 1; b <= n; ++b) {
      g[b] = frf_at(frf, df * static_cast<double>(b));
      const C s = 1.0 / (1.0 + kp * g[b]);
      h[b] = s / (1.0 - tw[b]);
    }
    h[0] = C(h[1].real(), 0.0);
    for (std::size_t b = 0; b <= n; ++b) e0[b] = h[b] * dr[b];
  }
  /// The signal at sample t of the cycle from its spectrum (the inverse real DFT).
  [[nodiscard]] double at(const std::array<C, N + 1>& e, std::size_t t) const noexcept {
    double v = e[0].real() + e[n].real() * ((t % 2 == 0) ? 1.0 : -1.0);
    for (std::size_t b = 1; b < n; ++b) v += 2.0 * (e[b] * std::conj(tw[(b * t) % L])).real();
    return v / static_cast<double>(L);
  }
  /// e_c = F^c e_0 after c cycles of the ILC (k, tau, the zero-phase band fc of ns sections);
  /// returns the largest |F| at the bins.
  double after(double k, double tau_s, double fc, std::size_t ns, unsigned c,
               std::array<C, N + 1>& en) const noexcept {
    en[0] = C{};  // Q(0) = 1 and G^(0) = 0: the mean error is learned away
    double worst = 0.0;
    for (std::size_t b = 1; b <= n; ++b) {
      const double w = 6.283185307179586 * df * static_cast<double>(b);
      const C gh = (1.0 + (kp - k * std::polar(1.0, w * tau_s)) * g[b]) / (1.0 + kp * g[b]);
      const C F = 1.0 - zero_phase_gain(df * static_cast<double>(b), fc, ns) * (1.0 - gh);
      worst = std::fmax(worst, std::abs(F));
      en[b] = e0[b] * std::pow(F, static_cast<double>(c));
    }
    return worst;
  }
  /// The same for a design with its learning filter (F = 1 - Q k L P).
  double after(const IlcChoice& d, double period_s, unsigned c, std::array<C, N + 1>& en) const noexcept {
    en[0] = C{};
    double worst = 0.0;
    for (std::size_t b = 1; b <= n; ++b) {
      const double f = df * static_cast<double>(b);
      const C l = learning_response(d, 6.283185307179586 * f * period_s);
      const C F = 1.0 - zero_phase_gain(f, d.cutoff_hz, d.sections) * d.k * l * g[b] / (1.0 + kp * g[b]);
      worst = std::fmax(worst, std::abs(F));
      en[b] = e0[b] * std::pow(F, static_cast<double>(c));
    }
    return worst;
  }
};
}  // namespace detail

/// choose_ilc over a cycle of the first cycle_samples (2..N) samples of the reference r
/// (position units of the FRF), with the move settled from sample settle_from on: the cycle an
/// Ilc<T, N> runs with IlcParams::cycle_samples. frf: sorted by frequency, > 0 Hz. The work
/// arrays are sized by N (about 112 N bytes of stack); the cost is O(cycle_samples^2) per
/// candidate.
template <std::size_t N>
[[nodiscard]] IlcChoice choose_ilc(std::span<const FrfPoint> frf, double kp, double period_s,
                                   const std::array<double, N>& r, std::size_t settle_from,
                                   const IlcSearchParams& sp, std::size_t cycle_samples = N) noexcept {
  using C = std::complex<double>;
  const std::size_t n = cycle_samples;
  IlcChoice best;
  if (!detail::usable_frf(frf) || !(kp > 0.0) || !(period_s > 0.0) || n < 2 || n > N || settle_from >= n ||
      is_error(sp.validate())) {
    best.status = Status::invalid_parameter;
    return best;
  }
  // an unstable P loop has no cycle-to-cycle prediction: said, not scored
  const GainMargin margin = p_loop_gain_margin(frf, kp);
  best.gain_margin = margin.value;
  best.gain_margin_hz = margin.freq_hz;
  if (!(best.gain_margin > 1.0)) {
    best.status = Status::inconsistent;
    return best;
  }
  const detail::CycleModel<N> m(frf, kp, period_s, r, n);
  // the maxima of e(t) over the cycle, before and from settle_from
  const auto maxima = [&](const std::array<C, N + 1>& e, double& move_max, double& settle_max) {
    move_max = 0.0;
    settle_max = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
      const double v = std::fabs(m.at(e, t));
      (t < settle_from ? move_max : settle_max) = std::fmax(t < settle_from ? move_max : settle_max, v);
    }
  };
  std::array<C, N + 1> en{};
  double p_move = 0.0, p_settle = 0.0;
  maxima(m.e0, p_move, p_settle);
  best.p_only_max = std::fmax(p_move, p_settle);
  best.status = Status::diverging;
  const double nyquist = 0.5 / period_s;
  const double fc_max = std::fmin(sp.cutoff_max_hz, 0.9 * nyquist);
  const double fc_min = std::fmin(sp.cutoff_min_hz, fc_max);
  // tau below the cycle length (IlcParams' rule); the same span in time at any loop rate
  const std::size_t tau_max = std::min(n - 1, static_cast<std::size_t>(std::lround(sp.tau_max_s / period_s)));
  for (std::size_t ik = 0; ik < sp.k_steps; ++ik) {
    const double kr = sp.k_steps == 1
                          ? sp.k_ratio_min
                          : sp.k_ratio_min + (sp.k_ratio_max - sp.k_ratio_min) * static_cast<double>(ik) /
                                                 static_cast<double>(sp.k_steps - 1);
    const double k = kr * kp;
    for (std::size_t tau = 0; tau <= tau_max; ++tau) {
      const double tau_s = static_cast<double>(tau) * period_s;
      for (std::size_t ns = sp.min_sections; ns <= sp.max_sections; ++ns)
        for (std::size_t ic = 0; ic < sp.cutoff_steps; ++ic) {
          const double fc =
              sp.cutoff_steps == 1
                  ? fc_max
                  : fc_min * std::pow(fc_max / fc_min,
                                      static_cast<double>(ic) / static_cast<double>(sp.cutoff_steps - 1));
          // the exact factor at every measured point: the growth bound
          double wf = 0.0, wf_hz = 0.0;
          for (const FrfPoint& p : frf) {
            if (p.freq_hz > nyquist) break;
            const double f = ilc_factor_filtered(p, kp, k, tau_s, zero_phase_gain(p.freq_hz, fc, ns));
            if (f > wf) {
              wf = f;
              wf_hz = p.freq_hz;
            }
          }
          if (!(wf <= sp.max_factor)) continue;
          ++best.candidates;
          (void)m.after(k, tau_s, fc, ns, sp.cycles, en);
          double mm = 0.0, sm = 0.0;
          maxima(en, mm, sm);
          const double score = std::fmax(mm / sp.move_tolerance, sm / sp.settle_tolerance);
          if (best.status != Status::ok || score < best.score)
            best = IlcChoice{.status = Status::ok,
                             .k = k,
                             .k_ratio = kr,
                             .tau_samples = tau,
                             .cutoff_hz = fc,
                             .sections = ns,
                             .worst_factor = wf,
                             .worst_factor_hz = wf_hz,
                             .p_only_max = best.p_only_max,
                             .move_max = mm,
                             .settle_max = sm,
                             .score = score,
                             .candidates = best.candidates,
                             .gain_margin = best.gain_margin,
                             .gain_margin_hz = best.gain_margin_hz};
        }
    }
  }
  // the learning filters, where eq. 4's best misses the targets: the first predicted within a quarter
  // of them (fewest taps, then lowest alpha, then the narrowest band), else the best score
  if (sp.learning_taps > 1 && !(best.status == Status::ok && best.score <= 1.0)) {
    IlcChoice lf = best;
    bool found = false;
    for (std::size_t taps = 2; taps <= sp.learning_taps && !found;
         taps = taps * 2 > sp.learning_taps && taps < sp.learning_taps ? sp.learning_taps : taps * 2)
      for (const double alpha : {0.5, 0.75, 1.0})
        for (std::size_t ns = sp.min_sections; ns <= sp.max_sections && !found; ++ns)
          for (std::size_t ic = 0; ic < sp.cutoff_steps && !found; ++ic) {
            const double fc =
                sp.cutoff_steps == 1
                    ? fc_max
                    : fc_min * std::pow(fc_max / fc_min,
                                        static_cast<double>(ic) / static_cast<double>(sp.cutoff_steps - 1));
            for (std::size_t tau = taps - 1; tau <= tau_max && !found; ++tau) {
              IlcChoice d{.status = Status::ok, .cutoff_hz = fc, .sections = ns};
              if (is_error(fit_learning_filter(frf, kp, period_s, tau, taps, alpha,
                                               std::fmin(1.5 * fc, 0.95 * nyquist), d)))
                continue;
              double wf = 0.0, wf_hz = 0.0;
              for (const FrfPoint& p : frf) {
                if (p.freq_hz > nyquist) break;
                const double f = design_factor(d, p, kp, period_s, zero_phase_gain(p.freq_hz, fc, ns));
                if (f > wf) wf = f, wf_hz = p.freq_hz;
              }
              if (!(wf <= sp.max_factor)) continue;
              ++best.candidates;
              (void)m.after(d, period_s, sp.cycles, en);
              double mm = 0.0, sm = 0.0;
              maxima(en, mm, sm);
              d.score = std::fmax(mm / sp.move_tolerance, sm / sp.settle_tolerance);
              if (lf.status == Status::ok && !(d.score < lf.score)) continue;
              d.k_ratio = d.k / kp;
              d.worst_factor = wf;
              d.worst_factor_hz = wf_hz;
              d.p_only_max = best.p_only_max;
              d.move_max = mm;
              d.settle_max = sm;
              lf = d;
              found = d.score <= 0.25;
            }
          }
    if (lf.status == Status::ok && (best.status != Status::ok || lf.score < best.score)) {
      lf.candidates = best.candidates;
      lf.gain_margin = best.gain_margin;
      lf.gain_margin_hz = best.gain_margin_hz;
      best = lf;
    }
  }
  if (best.status == Status::ok && best.score > 1.0) best.status = Status::warn_targets_missed;
  best.window_samples = ilc_window_samples(settle_from, sp.learn_after_s, period_s, n);
  return best;
}

/// What the ILC of a design learns over `cycles` cycles of the move r on the linear model the FRF
/// describes (choose_ilc's prediction): e_c = F^c e_0 and, since e = S (r - G v),
///   v_c = (e_0 - e_c) (1 + Kp G) / G.
/// A warm start for the machine's Ilc (Ilc::preload): learned on the model first, the machine then
/// learns only what the model misses (friction, ripple, the FRF's own error). out: the first
/// cycle_samples samples, in the command's unit. invalid_parameter as choose_ilc, or for a
/// design that is not ok; diverging (out all 0) when the design grows on the model: |F|^cycles
/// beyond 2 at a bin of the cycle (a warm start would carry that growth to the machine). With a
/// learning window (design.window_samples), out is 0 beyond it, as the Ilc's v^ from a cold start.
template <std::size_t N>
[[nodiscard]] Status ilc_model_learned(std::span<const FrfPoint> frf, double kp, double period_s,
                                       const std::array<double, N>& r, const IlcChoice& design,
                                       unsigned cycles, std::array<double, N>& out,
                                       std::size_t cycle_samples = N) noexcept {
  using C = std::complex<double>;
  const std::size_t n = cycle_samples;
  if (!detail::usable_frf(frf) || !(kp > 0.0) || !(period_s > 0.0) || n < 2 || n > N ||
      !is_usable(design.status) || !std::isfinite(design.k) || !(design.cutoff_hz > 0.0))
    return Status::invalid_parameter;
  const detail::CycleModel<N> m(frf, kp, period_s, r, n);
  std::array<C, N + 1> v{};
  out.fill(0.0);
  const double worst = design.taps > 1 || design.shape[0] != 1.0
                           ? m.after(design, period_s, cycles, v)
                           : m.after(design.k, static_cast<double>(design.tau_samples) * period_s,
                                     design.cutoff_hz, design.sections, cycles, v);
  if (!(std::pow(worst, static_cast<double>(cycles)) <= 2.0)) return Status::diverging;
  // at DC G -> infinity (an integrator): (1 + Kp G) / G -> Kp, and e_c(0) = 0 from the first cycle on
  v[0] = cycles > 0 ? kp * m.e0[0] : C{};
  for (std::size_t b = 1; b <= n; ++b) v[b] = (m.e0[b] - v[b]) * (1.0 + kp * m.g[b]) / m.g[b];
  // an Ilc with a learning window never learns beyond it: nor does its warm start
  const std::size_t learned = design.window_samples != 0 ? std::min(n, design.window_samples) : n;
  for (std::size_t t = 0; t < learned; ++t) out[t] = m.at(v, t);
  for (std::size_t t = 0; t < n; ++t)
    if (!std::isfinite(out[t])) return Status::not_finite;
  return Status::ok;
}

}  // namespace ptp::design
