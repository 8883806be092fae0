// SPDX-License-Identifier: MIT
// The CM-NCTF design of the firmware examples (fw_cm_nctf, fw_board): step I on the target from
// an open-loop run of the simulated Y ball-screw axis (the free deceleration, recorded every
// 10th sample to fit 16 KiB of RAM), and ptp_paper2's gains and notch (docs/paper2.md).
#pragma once

#include <ptp/design/nctf_design.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/sim/ball_screw.hpp>

#include <array>
#include <cmath>
#include <cstddef>

#include "platform.hpp"

namespace fw {

inline constexpr double kT_ms = 0.2;  // loop period (5 kHz)
inline double um(double m) { return m * 1e6; }

template <std::size_t M>
ptp::Status design_x_axis(ptp::NctfControllerParams<M>& p) {
  constexpr std::size_t kRec = 160, kDecim = 10;
  static std::array<double, kRec> x{}, v{};  // static: RAM, not stack
  // I: 2 A for 150 ms, then the drive cut, on the Y axis (as ptp_paper2); every 10th sample kept
  ptp::sim::BallScrew ol;
  require(ol.set_params(ptp::sim::BallScrewParams::y_axis()), "open-loop plant");
  std::size_t n = 0, cut = 0;
  double prev = um(ol.motor_position_measured());
  for (std::size_t k = 0; k < 8000 && n < kRec; ++k) {
    (void)ol.step(k < 750 ? 2.0 : 0.0);
    const double enc = um(ol.motor_position_measured());
    const double vel = (enc - prev) / kT_ms;
    prev = enc;
    if (k == 750) cut = n;
    if (k % kDecim == 0) {
      x[n] = um(ol.laser());
      v[n] = vel;
      ++n;
    }
  }
  std::size_t first = 0;
  const std::size_t nd = ptp::design::free_deceleration(v.data(), n, cut, first);
  const double span = std::fabs(x[first + nd - 1] - x[first]);
  const ptp::Status s =
      ptp::design::build_nct<M>(x.data() + first, v.data() + first, nd, span / (M - 1) * 1.02, 0.05, p.nct);
  p.pi = {.kp = 4.616,
          .ki_per_s = 3.278 * 1e3,
          .output_limit = 6.0,
          .sample_rate_hz = 1000.0 / kT_ms};  // ptp_paper2: zeta 2, K_Pu / 4
  p.notch = {.freq_hz = 259.2,
             .zeta = 1.0,
             .sample_rate_hz = 1000.0 / kT_ms,
             .d_micro = 0.211,
             .hysteresis = 0.5,
             .require_rest = true,
             .rest_rate = 1e-6,
             .fade_samples = 16,
             .dwell_samples = 100};  // step IV
  p.use_notch = true;
  return s;
}

}  // namespace fw
