// SPDX-License-Identifier: MIT
// ptp/sim/delay.hpp — the controller's computation delay in a simulated plant: the command of
// sample k is applied from sample k + d on (d = 0..3), held over each period (zero-order hold).
// A non-finite command is replaced by 0 before it can reach the plant's state.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>

namespace ptp::sim {

class CommandDelay {
 public:
  static constexpr int max_delay = 3;
  void reset() noexcept { pending_.fill(0.0); }
  /// Push this sample's command, return the one to apply now (d samples old).
  [[nodiscard]] double push(double cmd, int delay) noexcept {
    const double c = std::isfinite(cmd) ? cmd : 0.0;
    if (delay <= 0) return c;
    const auto d = static_cast<unsigned>(delay > max_delay ? max_delay : delay);
    const double out = pending_[0];
    // d >= 1 here (delay > 0): cppcheck 2.10 does not follow the early return above
    // cppcheck-suppress knownConditionTrueFalse
    for (unsigned i = 0; i + 1 < d; ++i) pending_[i] = pending_[i + 1];
    // cppcheck-suppress negativeContainerIndex
    pending_[d - 1] = c;
    return out;
  }

 private:
  std::array<double, max_delay> pending_{};
};

}  // namespace ptp::sim
