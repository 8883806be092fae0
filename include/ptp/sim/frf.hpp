// SPDX-License-Identifier: MIT
// ptp/sim/frf.hpp — frequency response of the linearised paper 1 stage for the ILC design
// helpers: G(s) = X / V_r (eq. 19a) times the computation delay and the zero-order hold.
//
//   G(s) = kv (s + kvi) / (m s^2 + b s + kv (s + kvi) H(s)) * 1/s * e^{-s d T} * ZOH(s)
//   H(s) = 1 / (1 + s / (2 pi f_lp)),  ZOH(s) = (1 - e^{-sT}) / (s T)
// Friction, cogging and the force limit are left out (they are not linear). Valid below the
// Nyquist frequency; a measured FRF can replace it point for point.
//
// linear_stage_frf treats the ZOH as a continuous filter, which is close to the sampled loop
// far below Nyquist only (-0.8 dB at 317 Hz, -6 dB at 447 Hz on the defaults). The *_sampled
// functions give the exact response of the sampled loop from the command u[k] to the reading
// y[k] that a measured FRF estimates: the aliases of the held command summed,
//   G(e^{jwT}) = (1 - e^{-jwT}) e^{-jwdT} sum_n P(j w_n) / (j w_n T),  w_n = w + n 2 pi / T
// (P: the plant without hold and delay), to a relative 1e-5 with 400 aliases each side.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <utility>

#include "../design/ilc_design.hpp"
#include "ball_screw.hpp"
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

namespace detail {
/// The sampled loop's response at f for a plant `plant(s)` held over `period` and delayed by
/// `delay` samples.
template <class Plant>
[[nodiscard]] design::FrfPoint sampled_frf(Plant plant, double period, int delay, double freq_hz) noexcept {
  using C = std::complex<double>;
  const double ws = 6.283185307179586 / period, w = 6.283185307179586 * freq_hz;
  C sum{};
  for (int n = -400; n <= 400; ++n) {
    const C s(0.0, w + n * ws);
    sum += plant(s) / (s * period);
  }
  const C z1 = std::polar(1.0, -w * period);
  const C g = sum * (1.0 - z1) * std::polar(1.0, -w * period * delay);
  return {freq_hz, std::abs(g), std::arg(g)};
}
}  // namespace detail

/// The sampled loop's FRF of the paper 1 stage: velocity command u[k] -> encoder reading y[k].
/// 0 < freq_hz < 1 / (2 period).
[[nodiscard]] inline design::FrfPoint linear_stage_frf_sampled(const LinearStageParams& p,
                                                               double freq_hz) noexcept {
  using C = std::complex<double>;
  return detail::sampled_frf(
      [&p](C s) {
        const C h = p.lowpass_hz > 0.0 ? 1.0 / (1.0 + s / (6.283185307179586 * p.lowpass_hz)) : C(1.0);
        return p.kv * (s + p.kvi) / (p.mass * s * s + p.damping * s + p.kv * (s + p.kvi) * h) / s;
      },
      p.period, p.delay_samples, freq_hz);
}

/// The FRF of what LinearStage simulates, its `substeps` semi-implicit Euler steps per period
/// included: the virtual machine's own response (a board example's, whose plant runs 20 substeps),
/// which leads the continuous model's at high frequencies (16 degrees at 447 Hz with 20, 1.7 with
/// 200). Exact for the linear part (no friction, force limit or disturbance): the period's
/// transition s(k+1) = A s(k) + B u(k - d) of the state (v_f, integral, v, x), composed from the
/// substeps, and G(z) = C (zI - A)^-1 B z^-d. 0 < freq_hz < 1 / (2 period).
[[nodiscard]] inline design::FrfPoint linear_stage_frf_simulated(const LinearStageParams& p,
                                                                 double freq_hz) noexcept {
  using C = std::complex<double>;
  using M = std::array<std::array<double, 5>, 4>;  // [A | B], the state (vf, integ, v, x)
  const double dt = p.period / p.substeps;
  const double a =
      p.lowpass_hz > 0.0 ? 1.0 - det_exp(-6.283185307179586 * p.lowpass_hz * dt) : 1.0;  // as the stage
  // one substep, in LinearStage::step's order, as rows over (vf, integ, v, x, u)
  M step{};
  const std::array<double, 5> vf{1.0 - a, 0.0, a, 0.0, 0.0};  // vf += a (v - vf)
  std::array<double, 5> ev{};                                 // ev = u - vf (vf as just updated)
  for (std::size_t j = 0; j < 5; ++j) ev[j] = -vf[j];
  ev[4] += 1.0;
  std::array<double, 5> integ = ev, v{}, x{};
  for (double& c : integ) c *= dt;
  integ[1] += 1.0;                                                        // integ += ev dt
  for (std::size_t j = 0; j < 5; ++j) v[j] = dt / p.mass * p.kv * ev[j];  // force kv (ev + kvi integ)
  v[1] += dt / p.mass * p.kv * p.kvi;
  v[2] += 1.0 - dt / p.mass * p.damping;  // v += (force - b v) dt / m
  for (std::size_t j = 0; j < 5; ++j) x[j] = dt * v[j];
  x[3] += 1.0;  // x += v dt, with v as just updated
  step = {vf, integ, v, x};
  M per = {{{1, 0, 0, 0, 0}, {0, 1, 0, 0, 0}, {0, 0, 1, 0, 0}, {0, 0, 0, 1, 0}}};  // identity, B = 0
  for (int n = 0; n < p.substeps; ++n) {                                           // per = step o per
    M next{};
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = 0; j < 5; ++j) {
        double sum = j == 4 ? step[i][4] : 0.0;
        for (std::size_t l = 0; l < 4; ++l) sum += step[i][l] * per[l][j];
        next[i][j] = sum;
      }
    per = next;
  }
  // (zI - A) s = B, by Gaussian elimination with partial pivoting; y = x = s[3]
  const C z = std::polar(1.0, 6.283185307179586 * freq_hz * p.period);
  std::array<std::array<C, 5>, 4> m{};
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 4; ++j) m[i][j] = (i == j ? z : C(0.0)) - per[i][j];
    m[i][4] = per[i][4];
  }
  for (std::size_t c = 0; c < 4; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < 4; ++r)
      if (std::abs(m[r][c]) > std::abs(m[piv][c])) piv = r;
    std::swap(m[c], m[piv]);
    for (std::size_t r = c + 1; r < 4; ++r) {
      const C f = m[r][c] / m[c][c];
      for (std::size_t j = c; j < 5; ++j) m[r][j] -= f * m[c][j];
    }
  }
  std::array<C, 4> s{};
  for (std::size_t i = 4; i-- > 0;) {
    C sum = m[i][4];
    for (std::size_t j = i + 1; j < 4; ++j) sum -= m[i][j] * s[j];
    s[i] = sum / m[i][i];
  }
  const C g = s[3] * std::pow(z, -p.delay_samples);
  return {freq_hz, std::abs(g), std::arg(g)};
}

/// The sampled loop's FRF of the paper 2 ball screw, linearised with the motor sliding (the
/// friction adds no stiffness, as BallScrewParams::nut_mode_hz): current command i[k] -> table
/// position y[k] [m/A]. With q = r theta, J_r = J / r^2, k(s) = Kn + Cn s:
///   X / I = (Km / r) k / ((J_r s^2 + (Csd / r^2) s + k)(M s^2 + k) - k^2)
/// The current limit is left out.
[[nodiscard]] inline design::FrfPoint ball_screw_frf_sampled(const BallScrewParams& p,
                                                             double freq_hz) noexcept {
  using C = std::complex<double>;
  const double r = p.screw_radius();
  return detail::sampled_frf(
      [&p, r](C s) {
        const C k = p.stiffness + p.nut_damping * s;
        const C motor = p.inertia / (r * r) * s * s + p.motor_viscous / (r * r) * s + k;
        return p.torque_constant / r * k / (motor * (p.table_mass * s * s + k) - k * k);
      },
      p.period, p.delay_samples, freq_hz);
}

}  // namespace ptp::sim
