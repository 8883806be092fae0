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

#include "../core/params.hpp"
#include "../core/status.hpp"
#include "delay.hpp"
#include "det_math.hpp"
#include "disturbance.hpp"
#include "friction.hpp"
#include "sensor.hpp"

namespace ptp::sim {

struct LinearStageParams {
  double period{1e-3};         ///< T [s] (paper 1: 1 kHz)
  int substeps{20};            ///< integration steps per period
  int delay_samples{1};        ///< computation delay in periods
  double mass{7.9};            ///< m [kg]
  double damping{87.0};        ///< b [N s/m]
  double kv{4000.0};           ///< drive velocity gain kvp*kf [N s/m]
  double kvi{50.0};            ///< drive integral corner [rad/s] (0: P-only drive)
  double lowpass_hz{80.0};     ///< velocity feedback filter H(s) cut-off [Hz] (0: none)
  double force_limit{1200.0};  ///< peak force [N]
  FrictionParams friction{.model = FrictionModel::coulomb, .coulomb = 8.0, .breakaway = 10.0};
  DisturbanceParams disturbance{.cogging_amplitude = 3.0, .ripple = 0.02, .random_std = 0.3};
  SensorParams encoder{.resolution = 0.5e-6, .seed = 7};

  static constexpr const char* block = "LinearStage";
  static constexpr const char* reference_note =
      "Paper 1's linear-motor stage (`sim::LinearStage`); its `friction`, `disturbance` and `encoder` are "
      "the structs of those names.";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("period", &LinearStageParams::period, "s", "control period T (the loop's)")
            .greater_than(0)
            .at_most(1),
        field("substeps", &LinearStageParams::substeps, "", "integration steps per period")
            .at_least(1)
            .at_most(10000),
        field("delay_samples", &LinearStageParams::delay_samples, "samples", "computation delay")
            .at_least(0)
            .at_most(3),
        field("mass", &LinearStageParams::mass, "kg", "moving mass m").greater_than(0),
        field("damping", &LinearStageParams::damping, "N s/m", "viscous damping b").at_least(0),
        field("kv", &LinearStageParams::kv, "N s/m", "drive velocity gain kvp kf (eq. 19a)").greater_than(0),
        field("kvi", &LinearStageParams::kvi, "rad/s", "drive integral corner; 0: P-only drive").at_least(0),
        field("lowpass_hz", &LinearStageParams::lowpass_hz, "Hz", "velocity feedback filter H(s); 0: none")
            .at_least(0),
        field("force_limit", &LinearStageParams::force_limit, "N", "peak drive force").greater_than(0)};
  }
  /// The fields, what the model can simulate, then friction, disturbance and encoder (an error there
  /// names that struct).
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    ErrorInfo e = check_fields(*this);
    if (is_error(e.status)) return e;
    // the drive's velocity pole (kv + b) / m resolved by one integration step (explicit in the
    // force; 0.026 at the defaults): a tiny mass would diverge
    if (!((kv + damping) * period / substeps / mass <= 1.0))
      return field_error<LinearStageParams>(Status::out_of_range, "mass");
    if (e = friction.check(); is_error(e.status)) return e;
    if (e = disturbance.check(); is_error(e.status)) return e;
    return encoder.check();
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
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
