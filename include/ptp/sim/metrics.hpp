// SPDX-License-Identifier: MIT
// ptp/sim/metrics.hpp — the figures of merit both papers report, over recorded signals.
//
// Signals are spans of samples at a fixed period T. Paper 1: overshoot, the delta-stabilised
// time t^_s = t_s - T_f (t_s: the time after which |e| stays <= delta_s, 5 um there), maximum
// tracking error, steady-state error, SSD between two signals (Table 2). Paper 2: XY radial
// (contour) error of a circle, trajectory overshoot of a square (diamond) path.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstddef>
#include <span>

namespace ptp::sim {

/// max |s|
[[nodiscard]] inline double max_abs(std::span<const double> s) noexcept {
  double m = 0.0;
  for (double v : s) m = std::fabs(v) > m ? std::fabs(v) : m;
  return m;
}
/// sqrt(mean(s^2)); 0 for an empty span
[[nodiscard]] inline double rms(std::span<const double> s) noexcept {
  if (s.empty()) return 0.0;
  double a = 0.0;
  for (double v : s) a += v * v;
  return std::sqrt(a / static_cast<double>(s.size()));
}
/// Sum of squared deviations sum (a_k - b_k)^2 over the common length.
[[nodiscard]] inline double ssd(std::span<const double> a, std::span<const double> b) noexcept {
  const std::size_t n = a.size() < b.size() ? a.size() : b.size();
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}
/// Overshoot of position x beyond `target` in the direction of a move from `start` (>= 0).
[[nodiscard]] inline double overshoot(std::span<const double> x, double start, double target) noexcept {
  const double dir = target >= start ? 1.0 : -1.0;
  double o = 0.0;
  for (double v : x) o = dir * (v - target) > o ? dir * (v - target) : o;
  return o;
}
/// t_s - T_f [s]: from `move_end` to the first sample after which |e| stays <= delta (t_s is
/// one period after the last sample with |e| > delta). 0 when |e| <= delta from move_end on.
/// A record that ends unsettled returns its whole length after move_end.
[[nodiscard]] inline double settle_time(std::span<const double> e, double period, double move_end,
                                        double delta) noexcept {
  const auto first = static_cast<std::size_t>(std::ceil(move_end / period - 1e-9));
  std::size_t last_bad = first;
  bool any = false;
  for (std::size_t k = first; k < e.size(); ++k) {
    if (std::fabs(e[k]) > delta) {
      last_bad = k;
      any = true;
    }
  }
  if (!any) return 0.0;
  return static_cast<double>(last_bad + 1 - first) * period;
}
/// Mean |e| over the last `n` samples (the steady-state error).
[[nodiscard]] inline double steady_state_error(std::span<const double> e, std::size_t n) noexcept {
  if (e.empty()) return 0.0;
  if (n == 0 || n > e.size()) n = e.size();
  double a = 0.0;
  for (std::size_t i = e.size() - n; i < e.size(); ++i) a += e[i];
  return std::fabs(a / static_cast<double>(n));
}
/// Radial error of an XY path against a circle of radius R centred at (cx, cy):
/// max | |p - c| - R | over the samples.
[[nodiscard]] inline double max_radial_error(std::span<const double> x, std::span<const double> y,
                                             double radius, double cx = 0.0, double cy = 0.0) noexcept {
  const std::size_t n = x.size() < y.size() ? x.size() : y.size();
  double m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::hypot(x[i] - cx, y[i] - cy) - radius;
    m = std::fabs(r) > m ? std::fabs(r) : m;
  }
  return m;
}
/// Radial error of an actual XY path against the reference path sample by sample:
/// max | |p_k| - |r_k| | — the contour error measure when the reference is a circle about 0.
[[nodiscard]] inline double max_radial_error_vs(std::span<const double> x, std::span<const double> y,
                                                std::span<const double> xr,
                                                std::span<const double> yr) noexcept {
  std::size_t n = x.size() < y.size() ? x.size() : y.size();
  n = n < xr.size() ? n : xr.size();
  n = n < yr.size() ? n : yr.size();
  double m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::hypot(x[i], y[i]) - std::hypot(xr[i], yr[i]);
    m = std::fabs(d) > m ? std::fabs(d) : m;
  }
  return m;
}
/// Trajectory overshoot of a square path: the triangular references of paper 2 (X and Y a
/// quarter period apart, amplitude A, centred at 0) trace the square |x| + |y| = A (a diamond).
/// Returns the largest excursion beyond it measured along an axis, max(|x| + |y| - A, 0): at a
/// corner that is how far the reversing axis runs past the reference (paper 2, Table 7).
[[nodiscard]] inline double square_overshoot(std::span<const double> x, std::span<const double> y,
                                             double amplitude) noexcept {
  const std::size_t n = x.size() < y.size() ? x.size() : y.size();
  double m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::fabs(x[i]) + std::fabs(y[i]) - amplitude;
    m = d > m ? d : m;
  }
  return m;
}
/// Lag of y behind x at the first crossing of `level` (linear interpolation), in seconds.
/// Negative when either never crosses.
[[nodiscard]] inline double crossing_lag(std::span<const double> x, std::span<const double> y, double level,
                                         double period) noexcept {
  const auto cross = [level](std::span<const double> s) {
    for (std::size_t k = 1; k < s.size(); ++k) {
      if ((s[k - 1] - level) * (s[k] - level) <= 0.0 && s[k] != s[k - 1])
        return static_cast<double>(k - 1) + (level - s[k - 1]) / (s[k] - s[k - 1]);
    }
    return -1.0;
  };
  const double cx = cross(x), cy = cross(y);
  if (cx < 0.0 || cy < 0.0) return -1.0;
  return (cy - cx) * period;
}

}  // namespace ptp::sim
