// SPDX-License-Identifier: MIT
// ptp/sim/random.hpp — a small deterministic PRNG for simulated noise.
//
// splitmix64 + Box–Muller: the same seed gives the same sequence on every compiler and target
// (std::normal_distribution is implementation-defined, so it is not used).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstdint>

namespace ptp::sim {

class Random {
 public:
  explicit constexpr Random(std::uint64_t seed = 1) noexcept : state_(seed) {}
  constexpr void seed(std::uint64_t s) noexcept {
    state_ = s;
    has_spare_ = false;
  }
  constexpr std::uint64_t next_u64() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in (0, 1): 53 random bits, never exactly 0.
  constexpr double uniform() noexcept {
    return (static_cast<double>(next_u64() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  /// Standard normal (Box–Muller; the second value is kept for the next call).
  double gaussian() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform(), u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    constexpr double two_pi = 6.283185307179586;
    spare_ = r * std::sin(two_pi * u2);
    has_spare_ = true;
    return r * std::cos(two_pi * u2);
  }

 private:
  std::uint64_t state_;
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace ptp::sim
