// SPDX-License-Identifier: MIT
// ptp/sim/frf.hpp — frequency response of the linearised paper 1 stage for the ILC design
// helpers: G(s) = X / V_r (eq. 19a) times the computation delay and the zero-order hold.
//
//   G(s) = kv (s + kvi) / (m s^2 + b s + kv (s + kvi) H(s)) * 1/s * e^{-s d T} * ZOH(s)
//   H(s) = 1 / (1 + s / (2 pi f_lp)),  ZOH(s) = (1 - e^{-sT}) / (s T)
// Friction, cogging and the force limit are left out (they are not linear). Valid below the
// Nyquist frequency; a measured FRF can replace it point for point.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <complex>

#include "../design/ilc_design.hpp"
#include "linear_stage.hpp"

namespace ptp::sim {

[[nodiscard]] inline design::FrfPoint linear_stage_frf(const LinearStageParams& p, double freq_hz) noexcept {
  using C = std::complex<double>;
  const double w = 6.283185307179586 * freq_hz;
  const C s(0.0, w);
  const C h = p.lowpass_hz > 0.0 ? 1.0 / (1.0 + s / (6.283185307179586 * p.lowpass_hz)) : C(1.0);
  const C vel = p.kv * (s + p.kvi) / (p.mass * s * s + p.damping * s + p.kv * (s + p.kvi) * h);
  const C delay = std::exp(-s * (p.delay_samples * p.period));
  const C zoh = w > 0.0 ? (1.0 - std::exp(-s * p.period)) / (s * p.period) : C(1.0);
  const C g = vel / s * delay * zoh;
  return {freq_hz, std::abs(g), std::arg(g)};
}

}  // namespace ptp::sim
