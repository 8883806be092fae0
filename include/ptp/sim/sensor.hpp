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

#include "../core/params.hpp"
#include "../core/status.hpp"
#include "random.hpp"

namespace ptp::sim {

/// A position sensor: quantisation to its count, optional Gaussian noise before it.
struct SensorParams {
  double resolution{0.0};  ///< count size [m] (0.5e-6 encoder, 1.24e-9 laser); 0 = ideal
  double noise_std{0.0};   ///< Gaussian noise before quantisation [m]
  std::uint64_t seed{1};

  static constexpr const char* block = "Sensor";
  static constexpr const char* reference_note = "The position sensor of a plant (`encoder`, `laser`).";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("resolution", &SensorParams::resolution, "m", "count size; 0 = ideal (no quantisation)")
            .at_least(0),
        field("noise_std", &SensorParams::noise_std, "m", "Gaussian noise added before quantisation")
            .at_least(0),
        field("seed", &SensorParams::seed, "", "the noise's seed (runs are deterministic)")};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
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
