// SPDX-License-Identifier: MIT
// ptp/sim/sensor.hpp — a position sensor: quantisation (encoder / laser counts) and noise.
//
// Quantisation rounds to the nearest count (an incremental encoder with its zero at x = 0
// truncates instead; rounding keeps the error symmetric, +-resolution/2). Noise is Gaussian,
// added before quantisation, from the sensor's own seeded generator.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstdint>

#include "../status.hpp"
#include "random.hpp"

namespace ptp::sim {

struct SensorParams {
  double resolution{0.0};  ///< count size (> 0), e.g. 0.5e-6 m encoder, 1.24e-9 m laser; 0 = ideal
  double noise_std{0.0};   ///< Gaussian noise before quantisation (>= 0)
  std::uint64_t seed{1};

  [[nodiscard]] Status validate() const noexcept {
    if (!(resolution >= 0.0) || !std::isfinite(resolution)) return Status::invalid_parameter;
    if (!(noise_std >= 0.0) || !std::isfinite(noise_std)) return Status::invalid_parameter;
    return Status::ok;
  }
};

/// Round to the nearest multiple of q (q <= 0: unchanged).
[[nodiscard]] inline double quantize(double x, double q) noexcept {
  return q > 0.0 ? q * std::round(x / q) : x;
}

class Sensor {
 public:
  Status set_params(const SensorParams& p) noexcept {
    const Status s = p.validate();
    if (is_ok(s)) {
      p_ = p;
      reset();
    }
    return s;
  }
  void reset() noexcept { rng_.seed(p_.seed); }
  [[nodiscard]] double measure(double x) noexcept {
    const double n = p_.noise_std > 0.0 ? p_.noise_std * rng_.gaussian() : 0.0;
    return quantize(x + n, p_.resolution);
  }
  [[nodiscard]] const SensorParams& params() const noexcept { return p_; }

 private:
  SensorParams p_{};
  Random rng_{1};
};

}  // namespace ptp::sim
