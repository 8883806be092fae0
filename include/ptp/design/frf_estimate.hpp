// SPDX-License-Identifier: MIT
// ptp/design/frf_estimate.hpp — a measured frequency response from a logged excitation: the
// averaged (Welch) cross spectra, the coherence of every point and how far it can be trusted, and
// the resonance a notch needs. Design-time code in double; nothing here runs in the interrupt.
//
// Three logged signals of equal length: the excitation x (what the Excitation block injected),
// the plant's input u (the command it received) and its output y (the position, relative to the
// start: formed in integer counts). With segments k of the record, windowed and detrended,
//   S_ab(f) = sum_k conj(A_k(f)) B_k(f)          (A_k, B_k: the segment's DTFT at f)
//   G(f)    = S_xy / S_xu                                          the estimate
//   gamma^2 = |S_xy|^2 / (S_xx S_yy) * |S_xu|^2 / (S_xx S_uu)      its coherence, in [0, 1]
// Open loop (x injected as the command, so u = x) this is the classic H1 = S_uy / S_uu with the
// usual coherence. Closed loop (x added to the controller's output, u = C(r - y) + x) it is the
// instrumented estimate: noise at y reaches u through C, so H1 from u and y alone would tend to
// -1/C where the noise dominates; x is uncorrelated with that noise, so S_xy / S_xu still gives G.
// The magnitude's relative standard error from n segments is sqrt((1 - gamma^2) / (2 n gamma^2))
// (Bendat & Piersol): a point with coherence below FrfEstimateParams::coherence_min is not trusted,
// and the design steps leave it out.
//
// Each frequency is evaluated directly (a rotating phasor over the segment, no FFT buffer), so the
// caller chooses the points: with a periodic excitation (a PRBS or multisine whose period divides
// the segment) and the rectangular window, the points on the segment's bins (frf_frequencies)
// see no leakage. Work O(points x record), no heap.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <complex>
#include <cstddef>
#include <span>

#include "../core/status.hpp"
#include "ilc_design.hpp"

namespace ptp::design {

enum class Detrend : unsigned char {
  none,    ///< the segments as logged
  mean,    ///< each segment's mean removed from each signal
  linear,  ///< each segment's least-squares line removed (an integrating plant's drift, a slow motion)
};

struct FrfEstimateParams {
  double sample_rate_hz{1000.0};      ///< the loop rate the signals were logged at
  std::size_t segment_samples{1024};  ///< samples per segment: the resolution is rate / segment
  double overlap_fraction{0.5};       ///< Welch overlap of consecutive segments, [0, 0.9]
  bool hann_window{true};             ///< false: rectangular (a periodic excitation filling the segment)
  Detrend detrend{Detrend::mean};     ///< what is removed from each segment before the window
  std::size_t skip_samples{0};        ///< the transient before the first segment
  double coherence_min{0.9};          ///< below it a point is not trusted, (0, 1)
  std::size_t min_segments{4};        ///< fewer averages and the coherence means nothing, >= 2

  [[nodiscard]] Status validate() const noexcept {
    if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz) || segment_samples < 16 ||
        !(overlap_fraction >= 0.0) || !(overlap_fraction <= 0.9) || !(coherence_min > 0.0) ||
        !(coherence_min < 1.0) || min_segments < 2)
      return Status::invalid_parameter;
    return Status::ok;
  }
  /// Samples from one segment's start to the next's (at least 1).
  [[nodiscard]] std::size_t hop() const noexcept {
    const auto h = static_cast<std::size_t>(static_cast<double>(segment_samples) * (1.0 - overlap_fraction));
    return h > 0 ? h : 1;
  }
  /// Segments a record of n samples gives.
  [[nodiscard]] std::size_t segments(std::size_t n) const noexcept {
    if (n < skip_samples + segment_samples) return 0;
    return (n - skip_samples - segment_samples) / hop() + 1;
  }
};

/// One measured point: the FRF value, its coherence and the relative standard error of its
/// magnitude. FrfPoint (the design steps' type) carries the value; `trusted` says whether to use it.
struct FrfEstimate {
  double freq_hz{0.0};
  double magnitude{0.0};
  double phase_rad{0.0};
  double coherence{0.0};        ///< gamma^2 in [0, 1]
  double magnitude_error{0.0};  ///< relative standard error of |G| (1 sigma)
  bool trusted{false};          ///< coherence >= coherence_min
  [[nodiscard]] FrfPoint point() const noexcept { return {freq_hz, magnitude, phase_rad}; }
};

struct FrfEstimateResult {
  Status status{Status::not_ready};
  std::size_t segments{0};  ///< averages per point
  std::size_t trusted{0};   ///< points at or above the coherence threshold
};

namespace detail {
/// Line a + b (n - c) fitted to v[0, L) by least squares (b = 0 for Detrend::mean, both 0 for none).
struct Trend {
  double a{0.0}, b{0.0}, c{0.0};
};
[[nodiscard]] inline Trend segment_trend(const double* v, std::size_t len, Detrend d) noexcept {
  Trend t;
  t.c = 0.5 * static_cast<double>(len - 1);
  if (d == Detrend::none) return t;
  double s0 = 0.0, s1 = 0.0, q = 0.0;
  for (std::size_t n = 0; n < len; ++n) {
    const double m = static_cast<double>(n) - t.c;
    s0 += v[n];
    s1 += v[n] * m;
    q += m * m;
  }
  t.a = s0 / static_cast<double>(len);
  if (d == Detrend::linear) t.b = s1 / q;
  return t;
}
}  // namespace detail

/// The estimate at each points[i].freq_hz (set by the caller, 0 < f < rate / 2): magnitude, phase
/// (in (-pi, pi]), coherence, error and trust are written. x, u, y: the same length. Status:
/// invalid_parameter (the parameters, a frequency or the lengths), not_finite (a NaN or Inf in a
/// signal: nothing is estimated), not_ready (fewer than min_segments segments), ill_conditioned
/// (a point where the excitation has no power: that point gets coherence 0, the others are
/// estimated), else ok. Not for the interrupt: O(points x record).
[[nodiscard]] inline FrfEstimateResult estimate_frf(std::span<const double> x, std::span<const double> u,
                                                    std::span<const double> y, const FrfEstimateParams& p,
                                                    std::span<FrfEstimate> points) noexcept {
  using C = std::complex<double>;
  FrfEstimateResult r;
  if (is_error(p.validate()) || u.size() != x.size() || y.size() != x.size() || points.empty()) {
    r.status = Status::invalid_parameter;
    return r;
  }
  for (const FrfEstimate& pt : points)
    if (!(pt.freq_hz > 0.0) || !(pt.freq_hz < 0.5 * p.sample_rate_hz)) {
      r.status = Status::invalid_parameter;
      return r;
    }
  for (std::size_t n = 0; n < x.size(); ++n)
    if (!std::isfinite(x[n]) || !std::isfinite(u[n]) || !std::isfinite(y[n])) {
      r.status = Status::not_finite;
      return r;
    }
  r.segments = p.segments(x.size());
  if (r.segments < p.min_segments) {
    r.segments = 0;
    r.status = Status::not_ready;
    return r;
  }
  const std::size_t len = p.segment_samples;
  const double two_pi = 6.283185307179586;
  r.status = Status::ok;
  for (FrfEstimate& pt : points) {
    const double w = two_pi * pt.freq_hz / p.sample_rate_hz;
    double sxx = 0.0, suu = 0.0, syy = 0.0, energy = 0.0;
    C sxu{}, sxy{};
    for (std::size_t k = 0; k < r.segments; ++k) {
      const std::size_t s = p.skip_samples + k * p.hop();
      const detail::Trend tx = detail::segment_trend(x.data() + s, len, p.detrend);
      const detail::Trend tu = detail::segment_trend(u.data() + s, len, p.detrend);
      const detail::Trend ty = detail::segment_trend(y.data() + s, len, p.detrend);
      C X{}, U{}, Y{}, ph{}, win{};
      const C rot = std::polar(1.0, -w), wrot = std::polar(1.0, two_pi / static_cast<double>(len));
      for (std::size_t n = 0; n < len; ++n) {
        if (n % 512 == 0) {  // exact phasors now and then: the recurrence's rounding stays ~1e-13
          ph = std::polar(1.0, -w * static_cast<double>(n));
          win = std::polar(1.0, two_pi * static_cast<double>(n) / static_cast<double>(len));
        }
        const double m = static_cast<double>(n) - tx.c;
        const double g = p.hann_window ? 0.5 - 0.5 * win.real() : 1.0;  // periodic Hann
        const C gp = g * ph;
        const double xn = (x[s + n] - tx.a - tx.b * m) * g;
        energy += xn * xn;
        X += xn * ph;
        U += (u[s + n] - tu.a - tu.b * m) * gp;
        Y += (y[s + n] - ty.a - ty.b * m) * gp;
        ph *= rot;
        win *= wrot;
      }
      sxx += std::norm(X);
      suu += std::norm(U);
      syy += std::norm(Y);
      sxu += std::conj(X) * U;
      sxy += std::conj(X) * Y;
    }
    // Parseval: the mean power per bin is the windowed energy. 100 dB below it, or an input that
    // does not follow the excitation, and this point has nothing to estimate from.
    if (!(sxx > 1e-10 * energy) || !(std::norm(sxu) > 1e-20 * sxx * suu)) {
      pt.magnitude = pt.phase_rad = pt.coherence = 0.0;
      pt.magnitude_error = INFINITY;
      pt.trusted = false;
      r.status = Status::ill_conditioned;
      continue;
    }
    const C g = sxy / sxu;
    pt.magnitude = std::abs(g);
    pt.phase_rad = std::arg(g);
    const double cy = syy > 0.0 ? std::norm(sxy) / (sxx * syy) : 0.0;
    const double cu = std::norm(sxu) / (sxx * suu);
    pt.coherence = std::fmin(1.0, cy * cu);
    const double nd = static_cast<double>(r.segments);
    pt.magnitude_error =
        pt.coherence > 0.0 ? std::sqrt((1.0 - pt.coherence) / (2.0 * nd * pt.coherence)) : INFINITY;
    pt.trusted = pt.coherence >= p.coherence_min;
    if (pt.trusted) ++r.trusted;
  }
  return r;
}

/// Up to out.size() frequencies from f_lo to f_hi, about `per_decade` per decade on a log scale,
/// each on a bin of the segment (a multiple of rate / segment, so a periodic excitation filling
/// the segment leaks nowhere), ascending, none twice, below rate / 2. Returns how many were
/// written; 0 for bad arguments.
[[nodiscard]] inline std::size_t frf_frequencies(const FrfEstimateParams& p, double f_lo, double f_hi,
                                                 double per_decade, std::span<double> out) noexcept {
  if (is_error(p.validate()) || !(f_lo > 0.0) || !(f_hi >= f_lo) || !(per_decade > 0.0) ||
      !(per_decade <= 1000.0) || !std::isfinite(f_hi) || out.empty())
    return 0;
  const double df = p.sample_rate_hz / static_cast<double>(p.segment_samples);
  const double top = std::fmin(f_hi, 0.5 * p.sample_rate_hz - 0.5 * df);
  std::size_t n = 0;
  double last_bin = 0.0;
  for (std::size_t i = 0; n < out.size(); ++i) {
    const double f = f_lo * std::pow(10.0, static_cast<double>(i) / per_decade);
    if (!(f <= top * (1.0 + 1e-12))) break;
    double bin = std::round(f / df);
    if (bin < 1.0) bin = 1.0;
    if (bin <= last_bin) continue;
    if (bin * df > top) break;
    out[n++] = bin * df;
    last_bin = bin;
  }
  return n;
}

/// A resonance read from a measured FRF: the peak of |G| (2 pi f)^order over the trusted points in
/// [f_lo, f_hi], where `order` removes the rigid body's roll-off (2 for current -> position, 1 for
/// velocity -> position). Found when the peak stands min_peak_db above the band's lowest trusted
/// level (a mass line is flat, a mode is not) and is not at the band's edge; the frequency is refined
/// by a parabola through the peak and its nearest trusted neighbours on a log scale. A sharp mode
/// often costs a point beside its peak its coherence (the window's leakage): that point is passed
/// over, unless it stands above the peak (then the peak may be there: not_ready).
struct FrfResonance {
  Status status{Status::not_ready};  ///< ok, not_ready (no peak), invalid_parameter
  double freq_hz{0.0};
  double peak_db{0.0};            ///< the peak over the band's low-frequency level
  std::size_t untrusted_near{0};  ///< untrusted points between the peak and its neighbours
};

[[nodiscard]] inline FrfResonance frf_resonance(std::span<const FrfEstimate> pts, int order, double f_lo,
                                                double f_hi, double min_peak_db = 6.0) noexcept {
  FrfResonance r;
  if (pts.size() < 3 || order < 0 || order > 4 || !(f_lo > 0.0) || !(f_hi > f_lo) || !(min_peak_db > 0.0)) {
    r.status = Status::invalid_parameter;
    return r;
  }
  const auto level = [&](std::size_t i) {
    return std::log10(pts[i].magnitude * std::pow(6.283185307179586 * pts[i].freq_hz, order)) * 20.0;
  };
  std::size_t best = pts.size(), first = pts.size(), last = 0;
  double low = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].freq_hz < f_lo || pts[i].freq_hz > f_hi || !pts[i].trusted || !(pts[i].magnitude > 0.0))
      continue;
    if (i > 0 && pts[i].freq_hz <= pts[i - 1].freq_hz) {
      r.status = Status::invalid_parameter;  // not ascending
      return r;
    }
    if (first == pts.size()) {
      first = i;
      low = level(i);
    }
    last = i;
    if (best == pts.size() || level(i) > level(best)) best = i;
  }
  if (best == pts.size() || best == first || best == last) return r;  // none, or a rising/falling edge
  // the nearest trusted neighbours (first and last are trusted, so both exist)
  std::size_t lo = best - 1, hi = best + 1;
  while (!pts[lo].trusted || !(pts[lo].magnitude > 0.0)) --lo;
  while (!pts[hi].trusted || !(pts[hi].magnitude > 0.0)) ++hi;
  r.untrusted_near = hi - lo - 2;
  for (std::size_t i = lo + 1; i < hi; ++i)
    if (i != best && pts[i].magnitude > 0.0 && level(i) > level(best)) return r;  // the peak may be there
  r.peak_db = level(best) - low;
  if (r.peak_db < min_peak_db) return r;
  // parabola in (log f, dB) through the three points: the vertex
  const double x0 = std::log(pts[lo].freq_hz), x1 = std::log(pts[best].freq_hz),
               x2 = std::log(pts[hi].freq_hz);
  const double y0 = level(lo), y1 = level(best), y2 = level(hi);
  const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1), a = (d12 - d01) / (x2 - x0);
  const double xv = a < 0.0 ? 0.5 * (x0 + x1) - d01 / (2.0 * a) : x1;
  r.freq_hz = std::exp(xv > x0 && xv < x2 ? xv : x1);
  r.status = Status::ok;
  return r;
}

}  // namespace ptp::design
