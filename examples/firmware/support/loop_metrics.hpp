// SPDX-License-Identifier: MIT
// Online move metrics for the firmware examples (no recorded arrays: RAM is 16 KiB). MoveMetrics
// in metres (the examples' main loops); CountMetrics from positions in integer counts, which a
// control interrupt can keep (no double), printed in nm at the end.
#pragma once

#include <ptp/axis/position.hpp>

#include <cmath>
#include <cstdint>

#include "platform.hpp"

namespace fw {

/// "prefix.what" in `out` (at most 47 characters), for a metric's name.
inline const char* metric_name(char (&out)[48], const char* prefix, const char* what) noexcept {
  int i = 0;
  for (const char* p = prefix; *p && i < 30; ++p) out[i++] = *p;
  out[i++] = '.';
  for (const char* p = what; *p && i < 46; ++p) out[i++] = *p;
  out[i] = '\0';
  return out;
}

struct MoveMetrics {
  double start{0}, target{0};
  std::int32_t end_sample{0};  // sample at which the reference reaches the target (T_f)
  double delta{5e-6};          // settle band [m]
  double overshoot{0}, max_err{0};
  std::int32_t last_bad{-1};

  void sample(std::int32_t k, double x_ref, double x) noexcept {
    const double e = x_ref - x;
    max_err = std::fabs(e) > max_err ? std::fabs(e) : max_err;
    const double dir = target >= start ? 1.0 : -1.0;
    const double o = dir * (x - target);
    overshoot = o > overshoot ? o : overshoot;
    if (k >= end_sample && std::fabs(e) > delta) last_bad = k;
  }
  /// t_s - T_f in samples (0 when within the band from T_f on).
  [[nodiscard]] std::int32_t settle_samples() const noexcept {
    return last_bad < end_sample ? 0 : last_bad + 1 - end_sample;
  }
  void print(const char* prefix) const noexcept {
    char name[48];
    metric_nm(metric_name(name, prefix, "overshoot_nm"), overshoot);
    metric(metric_name(name, prefix, "settle_samples"), settle_samples());
    metric_nm(metric_name(name, prefix, "max_err_nm"), max_err);
  }
};

/// The same metrics from absolute positions in counts: the error x_r - x and the overshoot beyond
/// the target as exact integer differences (Q32.32 counts); the settle band in counts.
struct CountMetrics {
  ptp::Position start{}, target{};
  std::int32_t end_sample{0};  // sample at which the reference reaches the target (T_f)
  std::int64_t band{0};        // settle band, Q32.32 counts
  std::int64_t overshoot{0}, max_err{0};
  std::int32_t last_bad{-1};

  CountMetrics() = default;
  CountMetrics(ptp::Position from, ptp::Position to, std::int32_t end, double band_counts) noexcept
      : start(from), target(to), end_sample(end), band(ptp::Displacement::from_double(band_counts).raw()) {}
  void sample(std::int32_t k, ptp::Position x_ref, ptp::Position x) noexcept {
    const std::int64_t e = (x_ref - x).raw(), ae = e < 0 ? -e : e;
    max_err = ae > max_err ? ae : max_err;
    const std::int64_t o = (target - start).raw() >= 0 ? (x - target).raw() : (target - x).raw();
    overshoot = o > overshoot ? o : overshoot;
    if (k >= end_sample && ae > band) last_bad = k;
  }
  [[nodiscard]] std::int32_t settle_samples() const noexcept {
    return last_bad < end_sample ? 0 : last_bad + 1 - end_sample;
  }
  /// Printed as MoveMetrics prints: nm (a count of `count_m` metres) and samples.
  void print(const char* prefix, double count_m) const noexcept {
    char name[48];
    metric_nm(metric_name(name, prefix, "overshoot_nm"), static_cast<double>(overshoot) * 0x1p-32 * count_m);
    metric(metric_name(name, prefix, "settle_samples"), settle_samples());
    metric_nm(metric_name(name, prefix, "max_err_nm"), static_cast<double>(max_err) * 0x1p-32 * count_m);
  }
};

}  // namespace fw
