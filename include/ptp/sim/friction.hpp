// SPDX-License-Identifier: MIT
// ptp/sim/friction.hpp — friction models for the host plants (linear N or rotary N·m alike).
//
//   viscous   F = sigma2 v
//   coulomb   Karnopp stick-slip: sticks while |applied| <= F_s (breakaway), slides with F_c
//   stribeck  as coulomb, sliding force g(v) = F_c + (F_s - F_c) exp(-(v/v_s)^2)
//   lugre     bristle state z: dz/dt = v - sigma0 |v| z / g(v); F = sigma0 z + sigma1 dz/dt
//             + sigma2 v. Pre-sliding displacement (elastic, before gross sliding) ~ F_c/sigma0.
// docs/design_notes.md: Coulomb stick-slip alone turns 100 nm steps into staircases; LuGre with ~0.1 um
// pre-sliding gives the smooth nanometre steps of paper 2. Coulomb stays the pessimistic case.
//
// advance() integrates one semi-implicit Euler step of  inertia * dv/dt = f_applied - F(v):
// a velocity that would cross zero is stopped at zero, so the next step decides stick or slip
// (no chattering and no tiny stick window to tune). LuGre's z uses the exact exponential
// solution for v held over the step, which stays stable at any speed.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstdint>

#include "../core/params.hpp"
#include "../core/status.hpp"
#include "det_math.hpp"

namespace ptp::sim {

enum class FrictionModel : std::uint8_t { none, viscous, coulomb, stribeck, lugre };

/// A friction model and its levels. Units follow the axis it acts on: N and m/s on a linear one,
/// N m and rad/s at a motor (paper 2's ball screw).
struct FrictionParams {
  FrictionModel model{FrictionModel::coulomb};
  double coulomb{0.0};            ///< F_c, sliding friction level
  double breakaway{0.0};          ///< F_s >= F_c, static (breakaway) level; 0 means = F_c
  double stribeck_velocity{0.0};  ///< v_s for stribeck/lugre curves; 0: no Stribeck dip
  double viscous{0.0};            ///< sigma2
  double sigma0{0.0};             ///< LuGre bristle stiffness (> 0 for lugre)
  double sigma1{0.0};             ///< LuGre bristle damping

  static constexpr const char* block = "Friction";
  static constexpr const char* reference_note =
      "A plant's friction (`friction`). Units follow the axis: N and m/s on paper 1's linear stage, N m "
      "and rad/s at paper 2's motor.";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("model", &FrictionParams::model, "",
              "0 none, 1 viscous, 2 coulomb (Karnopp stick-slip), 3 stribeck, 4 lugre")
            .at_least(0)
            .at_most(4),
        field("coulomb", &FrictionParams::coulomb, "N or N m", "sliding level F_c").at_least(0),
        field("breakaway", &FrictionParams::breakaway, "N or N m", "static level F_s >= F_c; 0: = F_c")
            .at_least(0),
        field("stribeck_velocity", &FrictionParams::stribeck_velocity, "m/s or rad/s",
              "Stribeck velocity v_s; 0: no dip")
            .at_least(0),
        field("viscous", &FrictionParams::viscous, "N s/m or N m s/rad", "viscous sigma2").at_least(0),
        field("sigma0", &FrictionParams::sigma0, "N/m or N m/rad", "LuGre bristle stiffness; > 0 for lugre")
            .at_least(0),
        field("sigma1", &FrictionParams::sigma1, "N s/m or N m s/rad", "LuGre bristle damping").at_least(0)};
  }

  [[nodiscard]] constexpr double fs() const noexcept { return breakaway > coulomb ? breakaway : coulomb; }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    const ErrorInfo e = check_fields(*this);
    if (is_error(e.status)) return e;
    if (breakaway != 0.0 && breakaway < coulomb)
      return field_error<FrictionParams>(Status::inconsistent, "breakaway");
    if (model == FrictionModel::lugre && !(sigma0 > 0.0))
      return field_error<FrictionParams>(Status::invalid_parameter, "sigma0");
    return e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

class Friction {
 public:
  struct Result {
    double v;      ///< velocity after the step
    double force;  ///< friction force used over the step (opposes motion)
    bool stuck;    ///< Karnopp models: the body is held at rest
  };

  Status set_params(const FrictionParams& p) noexcept {
    const Status s = p.validate();
    if (is_ok(s)) p_ = p;
    return s;
  }
  [[nodiscard]] const FrictionParams& params() const noexcept { return p_; }
  void reset() noexcept { z_ = 0.0; }
  /// LuGre bristle deflection (0 for other models).
  [[nodiscard]] double bristle() const noexcept { return z_; }

  /// Sliding friction magnitude at velocity v (Stribeck curve).
  [[nodiscard]] double g(double v) const noexcept {
    if (p_.stribeck_velocity > 0.0) {
      const double r = v / p_.stribeck_velocity;
      return p_.coulomb + (p_.fs() - p_.coulomb) * det_exp(-r * r);
    }
    return p_.coulomb;
  }

  /// One step of inertia * dv/dt = f_applied - F over dt.
  Result advance(double v, double f_applied, double inertia, double dt) noexcept {
    const double k = dt / inertia;
    switch (p_.model) {
      case FrictionModel::none:
        return {v + k * f_applied, 0.0, false};
      case FrictionModel::viscous: {
        const double f = p_.viscous * v;
        return {v + k * (f_applied - f), f, false};
      }
      case FrictionModel::lugre: {
        const double gv = g(v);
        const double a = gv > 0.0 ? p_.sigma0 * std::fabs(v) / gv : 0.0;
        const double z0 = z_;
        if (a * dt < 1e-12) {
          z_ += v * dt;
        } else {
          const double zss = v / a;
          z_ = zss + (z_ - zss) * det_exp(-a * dt);
        }
        const double f = p_.sigma0 * z_ + p_.sigma1 * (z_ - z0) / dt + p_.viscous * v;
        return {v + k * (f_applied - f), f, false};
      }
      case FrictionModel::coulomb:
      case FrictionModel::stribeck:
        break;
    }
    // Karnopp: at rest, stay at rest unless the applied force beats the breakaway level.
    if (v == 0.0) {
      if (std::fabs(f_applied) <= p_.fs()) return {0.0, f_applied, true};
      const double f = std::copysign(g(0.0), f_applied);
      return {v + k * (f_applied - f), f, false};
    }
    const double f = std::copysign(g(v), v) + p_.viscous * v;
    return {cross_zero(v, v + k * (f_applied - f)), f, false};
  }

 private:
  static double cross_zero(double v0, double v1) noexcept {
    return (v0 > 0.0) != (v1 > 0.0) && v0 != 0.0 ? 0.0 : v1;
  }

  FrictionParams p_{};
  double z_{0.0};
};

}  // namespace ptp::sim
