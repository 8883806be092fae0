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

#include <cmath>
#include <complex>
#include <cstddef>
#include <span>

#include "../status.hpp"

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

}  // namespace ptp::design
