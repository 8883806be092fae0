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
//   IV  the notch frequency and the micro-dynamic range from the open-loop step response.
// Everything is allocation-free and in double (design-time code; it can also run on a target).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>

#include "../nct_table.hpp"
#include "../status.hpp"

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
  const double h = 0.3 * amp;
  double first = -1, last = -1, prev = 0;
  std::size_t crossings = 0;
  bool armed = false;
  for (std::size_t k = window; k + window < n; ++k) {
    const double d = dev(k);
    if (d < -h) armed = true;
    if (armed && k > window && prev < 0 && d >= 0) {
      const double t = static_cast<double>(k) - d / (d - prev);
      if (first < 0) first = t;
      last = t;
      ++crossings;
      armed = false;
    }
    prev = d;
  }
  if (crossings < 3 || !(amp > 0.0)) {
    r.status = Status::not_ready;
    return r;
  }
  r.freq_hz = fs * static_cast<double>(crossings - 1) / (last - first);
  r.amplitude = amp;
  r.status = Status::ok;
  return r;
}

}  // namespace ptp::design
