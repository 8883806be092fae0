// SPDX-License-Identifier: MIT
// Controller parameters as constants, in the form ptp_tune writes them (docs/tools.md): the
// firmware configures its blocks from these at compile time (06_static.cpp), so the image holds
// only the scalar-typed coefficients. Values: the X axis design of docs/paper2.md (NCT from a
// free deceleration of 6.4 m/s^2 up to 100 mm/s, PI from step III, the notch from step IV) and
// the paper 1 FIR of docs/paper1.md (7 taps), SMC as in the paper.
#pragma once

#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper2/nctf_controller.hpp>

#include <cstddef>

namespace fw::tuned {

inline constexpr std::size_t kNctPoints = 64;
// f(x) of a constant deceleration a: f = sqrt(2 a x), here by Newton's method (constexpr)
constexpr double cx_sqrt(double v) {
  double r = v > 1.0 ? v : 1.0;
  for (int i = 0; i < 60; ++i) r = 0.5 * (r + v / r);
  return v > 0.0 ? r : 0.0;
}
constexpr ptp::NctTableParams<kNctPoints> nct() {
  ptp::NctTableParams<kNctPoints> p;
  p.spacing = 12.5;  // um
  for (std::size_t i = 0; i < kNctPoints; ++i) {
    const double f = cx_sqrt(2.0 * 6.4e-3 * p.spacing * static_cast<double>(i));  // um/ms
    p.rate[i] = f < 100.0 ? f : 100.0;
  }
  p.alpha = p.rate[1] / p.spacing;
  return p;
}
inline constexpr ptp::NctfControllerParams<kNctPoints> kNctf{
    .nct = nct(),
    .pi = {.kp = 4.616, .ki_per_s = 3278.0, .output_limit = 6.0, .sample_rate_hz = 5000.0},
    .notch = {.freq_hz = 259.2,
              .zeta = 1.0,
              .sample_rate_hz = 5000.0,
              .d_micro = 0.211,
              .hysteresis = 0.5,
              .require_rest = true,
              .rest_rate = 1e-6,
              .fade_samples = 16,
              .dwell_samples = 100},
    .use_notch = true};

// paper 1: P (Kp 200 counts per count), Fir<3,4> after eq. 16, SMC (lambda 1, delta 8 counts)
inline constexpr ptp::PControlParams kP{.kp = 200.0 * 0.5e-6 * 32768.0};
inline constexpr ptp::FirParams<7> kFir{.w = {0.0213, -0.1182, 0.4031, 0.8813, -0.6274, 0.3109, -0.0539}};
inline constexpr ptp::SlidingModeParams kSmc{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 0.05};
// ours: FirIncrement<10,8> on the reference's increments and its one-pole tail (the fit of
// docs/paper1.md, in command per count of increment)
inline constexpr ptp::FirIncrementParams<18> kFirInc{
    .c = {1.47e-3, -3.86e-3, 4.27e-3, -2.24e-3, 0.37e-3, 1.25e-3, 1.62e-3, 1.0e-3, 0.1e-3, -0.87e-3, -1.12e-3,
          0.63e-3, 4.76e-3, 7.4e-3, 5.0e-3, -1.14e-3, -6.76e-3, 3.57e-3}};
inline constexpr ptp::OnePoleTailParams kTail{.pole = 0.951229425, .gain = 1.07e-3};

}  // namespace fw::tuned
