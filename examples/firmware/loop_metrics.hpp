// SPDX-License-Identifier: MIT
// Online move metrics for the firmware examples (no recorded arrays: RAM is 16 KiB).
#pragma once

#include <cmath>
#include <cstdint>

#include "platform.hpp"

namespace fw {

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
    const auto put = [&](const char* what) {
      int i = 0;
      for (const char* p = prefix; *p && i < 30; ++p) name[i++] = *p;
      name[i++] = '.';
      for (const char* p = what; *p && i < 46; ++p) name[i++] = *p;
      name[i] = '\0';
      return name;
    };
    metric_nm(put("overshoot_nm"), overshoot);
    metric(put("settle_samples"), settle_samples());
    metric_nm(put("max_err_nm"), max_err);
  }
};

}  // namespace fw
