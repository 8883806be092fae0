// SPDX-License-Identifier: MIT
// ptp/sim/linear_stage.hpp — the linear-motor table of paper 1 (Wu et al., eq. 19, App. C).
//
// The position controller outputs a velocity reference v_r; the drive closes a velocity PI
// loop on a low-pass filtered velocity and drives the motor force:
//
//   F_cmd = kv * (e_v + kvi * integral(e_v)),  e_v = v_r - v_f,  kv = kvp * kf     (eq. 19a)
//   dv_f/dt = 2 pi f_lp (v - v_f)                                  H(s), 80 Hz first order
//   m dv/dt = sat(F_cmd) * (1 + ripple(x)) - b v - friction - cogging(x) + random + impulse
//
// The controller output is held (zero-order hold) over each period T and applied after
// `delay_samples` periods (one-sample computation delay). Continuous dynamics integrate with
// `substeps` fixed semi-implicit Euler steps per period: deterministic, bit-identical runs.
//
// Units are SI throughout (m, m/s, N). The paper's Table 1 gains are drive units; the SI values
// here reproduce its P-only behaviour (docs/design_notes.md): kv = kvp*kf ~ 4000 N s/m, kvi = 50 rad/s
// (docs/simulation.md).
// Allocation-free, so the same plant can run on a target.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>

#include "../status.hpp"
#include "delay.hpp"
#include "det_math.hpp"
#include "disturbance.hpp"
#include "friction.hpp"
#include "sensor.hpp"

namespace ptp::sim {

struct LinearStageParams {
  double period{1e-3};         ///< T [s] (paper 1: 1 kHz)
  int substeps{20};            ///< integration steps per period, >= 1
  int delay_samples{1};        ///< computation delay in periods, 0..3
  double mass{7.9};            ///< m [kg]
  double damping{87.0};        ///< b [N s/m]
  double kv{4000.0};           ///< drive velocity gain kvp*kf [N s/m]
  double kvi{50.0};            ///< drive integral corner [rad/s] (0: P-only drive)
  double lowpass_hz{80.0};     ///< velocity feedback filter H(s) cut-off [Hz] (0: none)
  double force_limit{1200.0};  ///< peak force [N]
  FrictionParams friction{FrictionModel::coulomb, 8.0, 10.0, 0.0, 0.0, 0.0, 0.0};
  DisturbanceParams disturbance{3.0, 0.016, 0.0, 0.02, 0.016, 0.3, 1, -1.0, 0.0, 0.0};
  SensorParams encoder{0.5e-6, 0.0, 7};

  [[nodiscard]] Status validate() const noexcept {
    const auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
    const auto nonneg = [](double v) { return v >= 0.0 && std::isfinite(v); };
    if (!pos(period) || !pos(mass) || !nonneg(damping) || !pos(kv) || !nonneg(kvi) || !nonneg(lowpass_hz) ||
        !pos(force_limit))
      return Status::invalid_parameter;
    if (substeps < 1 || substeps > 10000 || delay_samples < 0 || delay_samples > 3)
      return Status::invalid_parameter;
    // what the model can simulate: the drive's velocity pole (kv + b) / m resolved by one
    // integration step (explicit in the force; 0.026 at the defaults): a tiny mass would diverge
    if (!((kv + damping) * period / substeps / mass <= 1.0)) return Status::out_of_range;
    return worst(worst(friction.validate(), disturbance.validate()), encoder.validate());
  }
};

class LinearStage {
 public:
  LinearStage() noexcept { (void)set_params(LinearStageParams{}); }

  /// Validate and take the parameters (then reset). Rejected parameters change nothing.
  Status set_params(const LinearStageParams& p) noexcept {
    const Status s = p.validate();
    if (is_error(s)) return s;
    p_ = p;
    dt_ = p.period / p.substeps;
    lpf_alpha_ = p.lowpass_hz > 0.0 ? 1.0 - det_exp(-2.0 * 3.141592653589793 * p.lowpass_hz * dt_) : 1.0;
    (void)friction_.set_params(p.friction);
    (void)dist_.set_params(p.disturbance);
    (void)encoder_.set_params(p.encoder);
    reset();
    return s;
  }
  [[nodiscard]] const LinearStageParams& params() const noexcept { return p_; }

  /// At rest at x0, drive integrator and filters empty, noise generators re-seeded.
  void reset(double x0 = 0.0) noexcept {
    x_ = x0;
    v_ = vf_ = integ_ = force_ = 0.0;
    t_ = 0.0;
    delay_.reset();
    friction_.reset();
    dist_.reset();
    encoder_.reset();
    measured_ = encoder_.measure(x_);
  }

  /// Apply the controller output of this sample and advance one period; returns the encoder
  /// reading at the next sample.
  double step(double v_ref) noexcept {
    // one-sample (or more) computation delay, then zero-order hold over the period
    const double u_applied = delay_.push(v_ref, p_.delay_samples);

    dist_.new_period();
    const double dt = dt_;
    for (int i = 0; i < p_.substeps; ++i) {
      vf_ += lpf_alpha_ * (v_ - vf_);  // H(s): exact first-order update for v held over dt
      const double ev = u_applied - vf_;
      const double cmd = p_.kv * (ev + p_.kvi * integ_);
      const bool sat_hi = cmd > p_.force_limit, sat_lo = cmd < -p_.force_limit;
      force_ = sat_hi ? p_.force_limit : (sat_lo ? -p_.force_limit : cmd);
      // drive anti-windup: hold the integrator while saturated in the direction of the error
      if (!((sat_hi && ev > 0.0) || (sat_lo && ev < 0.0))) integ_ += ev * dt;
      const double applied = dist_.thrust(force_, x_) - p_.damping * v_ + dist_.external(x_, t_);
      v_ = friction_.advance(v_, applied, p_.mass, dt).v;
      x_ += v_ * dt;
      t_ += dt;
    }
    measured_ = encoder_.measure(x_);
    return measured_;
  }

  [[nodiscard]] double position() const noexcept { return x_; }         ///< true position [m]
  [[nodiscard]] double velocity() const noexcept { return v_; }         ///< true velocity [m/s]
  [[nodiscard]] double measured() const noexcept { return measured_; }  ///< last encoder reading
  [[nodiscard]] double force() const noexcept { return force_; }        ///< motor force [N]
  [[nodiscard]] double time() const noexcept { return t_; }

 private:
  LinearStageParams p_{};
  Friction friction_{};
  Disturbance dist_{};
  Sensor encoder_{};
  CommandDelay delay_{};
  double dt_{1e-3 / 20}, lpf_alpha_{1.0};
  double x_{0.0}, v_{0.0}, vf_{0.0}, integ_{0.0}, force_{0.0}, t_{0.0}, measured_{0.0};
};

}  // namespace ptp::sim
