// SPDX-License-Identifier: MIT
// ptp/sim/disturbance.hpp — external forces on a simulated axis.
//
//   cogging   -A_c sin(2 pi x / p_c + phi)        position-dependent detent force
//   ripple    thrust * (1 + r sin(2 pi x / p_r))  multiplicative force ripple
//   random    seeded Gaussian force, constant over one control period (deterministic)
//   impulse   a rectangular force pulse (the "hammer" of paper 1 case 4)
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstdint>

#include "../status.hpp"
#include "random.hpp"

namespace ptp::sim {

struct DisturbanceParams {
  double cogging_amplitude{0.0};  ///< A_c [N or N·m]
  double cogging_pitch{0.016};    ///< p_c [m or rad], > 0
  double cogging_phase{0.0};      ///< phi [rad]
  double ripple{0.0};             ///< r, fraction of the thrust (0.02 = 2 %), in [0, 1)
  double ripple_pitch{0.016};     ///< p_r > 0
  double random_std{0.0};         ///< random force standard deviation (>= 0)
  std::uint64_t seed{1};
  double impulse_time{-1.0};     ///< start of the pulse [s]; negative = none
  double impulse_force{0.0};     ///< pulse force
  double impulse_duration{0.0};  ///< pulse length [s] (>= 0)

  [[nodiscard]] Status validate() const noexcept {
    const auto fin = [](double v) { return std::isfinite(v); };
    if (!fin(cogging_amplitude) || !fin(cogging_phase) || !fin(impulse_time) || !fin(impulse_force))
      return Status::invalid_parameter;
    if (!(cogging_pitch > 0.0) || !(ripple_pitch > 0.0) || !fin(cogging_pitch) || !fin(ripple_pitch))
      return Status::invalid_parameter;
    if (!(ripple >= 0.0 && ripple < 1.0)) return Status::invalid_parameter;
    if (!(random_std >= 0.0) || !fin(random_std)) return Status::invalid_parameter;
    if (!(impulse_duration >= 0.0) || !fin(impulse_duration)) return Status::invalid_parameter;
    return Status::ok;
  }
};

class Disturbance {
 public:
  Status set_params(const DisturbanceParams& p) noexcept {
    const Status s = p.validate();
    if (is_ok(s)) {
      p_ = p;
      reset();
    }
    return s;
  }
  void reset() noexcept {
    rng_.seed(p_.seed);
    random_force_ = 0.0;
  }
  /// Draw the random force for the next control period.
  void new_period() noexcept { random_force_ = p_.random_std > 0.0 ? p_.random_std * rng_.gaussian() : 0.0; }

  /// Thrust after force ripple at position x.
  [[nodiscard]] double thrust(double f, double x) const noexcept {
    return p_.ripple > 0.0 ? f * (1.0 + p_.ripple * std::sin(two_pi * x / p_.ripple_pitch)) : f;
  }
  /// Sum of the external forces at position x and time t (cogging + random + impulse).
  [[nodiscard]] double external(double x, double t) const noexcept {
    double f = random_force_;
    if (p_.cogging_amplitude != 0.0)
      f -= p_.cogging_amplitude * std::sin(two_pi * x / p_.cogging_pitch + p_.cogging_phase);
    if (p_.impulse_time >= 0.0 && t >= p_.impulse_time && t < p_.impulse_time + p_.impulse_duration)
      f += p_.impulse_force;
    return f;
  }
  [[nodiscard]] const DisturbanceParams& params() const noexcept { return p_; }

 private:
  static constexpr double two_pi = 6.283185307179586;
  DisturbanceParams p_{};
  Random rng_{1};
  double random_force_{0.0};
};

}  // namespace ptp::sim
