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

#include "../core/params.hpp"
#include "../core/status.hpp"
#include "random.hpp"

namespace ptp::sim {

/// External forces on the moving part (the table) of a plant: N, at positions in m.
struct DisturbanceParams {
  double cogging_amplitude{0.0};  ///< A_c [N]
  double cogging_pitch{0.016};    ///< p_c [m]
  double cogging_phase{0.0};      ///< phi [rad]
  double ripple{0.0};             ///< r, fraction of the thrust (0.02 = 2 %)
  double ripple_pitch{0.016};     ///< p_r [m]
  double random_std{0.0};         ///< random force standard deviation [N]
  std::uint64_t seed{1};
  double impulse_time{-1.0};     ///< start of the pulse [s]; negative = none
  double impulse_force{0.0};     ///< pulse force [N]
  double impulse_duration{0.0};  ///< pulse length [s]

  static constexpr const char* block = "Disturbance";
  static constexpr const char* reference_note = "External forces on a plant's table (`disturbance`).";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("cogging_amplitude", &DisturbanceParams::cogging_amplitude, "N",
              "cogging A_c: -A_c sin(2 pi x / p_c + phi)"),
        field("cogging_pitch", &DisturbanceParams::cogging_pitch, "m", "cogging pitch p_c").greater_than(0),
        field("cogging_phase", &DisturbanceParams::cogging_phase, "rad", "cogging phase phi"),
        field("ripple", &DisturbanceParams::ripple, "", "force ripple r: thrust (1 + r sin(2 pi x / p_r))")
            .at_least(0)
            .less_than(1),
        field("ripple_pitch", &DisturbanceParams::ripple_pitch, "m", "ripple pitch p_r").greater_than(0),
        field("random_std", &DisturbanceParams::random_std, "N", "Gaussian force, held over a period")
            .at_least(0),
        field("seed", &DisturbanceParams::seed, "", "the random force's seed"),
        field("impulse_time", &DisturbanceParams::impulse_time, "s",
              "start of a force pulse; negative = none"),
        field("impulse_force", &DisturbanceParams::impulse_force, "N", "the pulse's force"),
        field("impulse_duration", &DisturbanceParams::impulse_duration, "s", "the pulse's length")
            .at_least(0)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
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
