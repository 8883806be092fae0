// SPDX-License-Identifier: MIT
// ptp/sim/ball_screw.hpp — the two-mass ball-screw axis of paper 2 (Sato & Maeda, Fig. 2,
// Table 1).
//
// Motor (inertia J, torque constant Km) turns a screw of lead l; the nut couples the table
// (mass M) through stiffness Kn and damping Cn. With r = l / (2 pi):
//
//   f_n = Kn (r theta - x) + Cn (r omega - v)                     nut force on the table [N]
//   J domega/dt = Km i - r f_n - Csd omega - T_fric(omega)         motor side [N m]
//   M dv/dt     = f_n + f_dist                                     table side [N]
//
// The current command is limited to +-u_s, held over each period T (5 kHz) and applied after
// `delay_samples` periods. Friction acts at the motor, in N m (Table 1 gives it as a torque).
// Outputs: table position from the laser (1.24 nm counts), motor angle from the motor encoder
// and the true motor velocity. Semi-implicit Euler with `substeps` steps per period.
//
// Design.md: the table inertia seen at the motor (M r^2) is ~1 % of J, so X and Y differ
// mainly in friction and in X's lightly damped ~255 Hz nut mode.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>

#include "../core/params.hpp"
#include "../core/status.hpp"
#include "delay.hpp"
#include "disturbance.hpp"
#include "friction.hpp"
#include "sensor.hpp"

namespace ptp::sim {

struct BallScrewParams {
  double period{2e-4};            ///< T [s] (5 kHz)
  int substeps{10};               ///< integration steps per period
  int delay_samples{1};           ///< computation delay in periods
  double inertia{1.81e-4};        ///< J [kg m^2]
  double torque_constant{0.172};  ///< Km [N m/A]
  double lead{2e-3};              ///< screw lead [m/rev]
  double table_mass{17.5};        ///< M [kg]
  double stiffness{4.5e7};        ///< Kn [N/m]
  double nut_damping{2300.0};     ///< Cn [N s/m]
  double motor_viscous{0.001};    ///< Csd [N m s/rad]
  double current_limit{3.0};      ///< u_s [A] (not stated in the paper; 3 A is plausible)
  /// X-axis LuGre: sigma0 = Tc / (0.1 um / r) for 0.1 um pre-sliding, sigma1 = 2 sqrt(sigma0 J).
  FrictionParams friction{.model = FrictionModel::lugre,
                          .coulomb = 0.090,
                          .breakaway = 0.090,
                          .sigma0 = 286.479,
                          .sigma1 = 0.45541};
  DisturbanceParams disturbance{};  ///< forces on the table [N]
  SensorParams laser{.resolution = 1.24e-9, .seed = 11};
  double encoder_counts_per_rev{1048576.0};  ///< motor encoder (2^20; 0 = ideal)

  static constexpr const char* block = "BallScrew";
  static constexpr const char* reference_note =
      "Paper 2's two-mass ball-screw axis (`sim::BallScrew`); its `friction` acts at the motor (N m), its "
      "`disturbance` on the table and its `laser` measures the table.";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("period", &BallScrewParams::period, "s", "control period T (the loop's)")
            .greater_than(0)
            .at_most(1),
        field("substeps", &BallScrewParams::substeps, "", "integration steps per period")
            .at_least(1)
            .at_most(10000),
        field("delay_samples", &BallScrewParams::delay_samples, "samples", "computation delay")
            .at_least(0)
            .at_most(3),
        field("inertia", &BallScrewParams::inertia, "kg m^2", "motor and screw inertia J").greater_than(0),
        field("torque_constant", &BallScrewParams::torque_constant, "N m/A", "motor torque constant Km")
            .greater_than(0),
        field("lead", &BallScrewParams::lead, "m/rev", "screw lead l").greater_than(0),
        field("table_mass", &BallScrewParams::table_mass, "kg", "table mass M").greater_than(0),
        field("stiffness", &BallScrewParams::stiffness, "N/m", "nut stiffness Kn").greater_than(0),
        field("nut_damping", &BallScrewParams::nut_damping, "N s/m", "nut damping Cn").at_least(0),
        field("motor_viscous", &BallScrewParams::motor_viscous, "N m s/rad", "motor viscous friction Csd")
            .at_least(0),
        field("current_limit", &BallScrewParams::current_limit, "A", "amplifier limit u_s").greater_than(0),
        field("encoder_counts_per_rev", &BallScrewParams::encoder_counts_per_rev, "counts/rev",
              "motor encoder; 0 = ideal")
            .at_least(0)};
  }

  [[nodiscard]] double screw_radius() const noexcept { return lead / 6.283185307179586; }
  /// The nut mode of the linearised two-mass model (the motor sliding, so the friction adds no
  /// stiffness): reduced mass 1/m = 1/M + r^2/J, damped natural frequency [Hz]. What step IV of
  /// the design procedure should find; the tests compare its estimate with this.
  [[nodiscard]] double nut_mode_hz() const noexcept {
    const double r = screw_radius(), m = 1.0 / (1.0 / table_mass + r * r / inertia);
    const double wn = std::sqrt(stiffness / m), zeta = nut_damping / (2.0 * std::sqrt(stiffness * m));
    return zeta < 1.0 ? wn * std::sqrt(1.0 - zeta * zeta) / 6.283185307179586 : 0.0;
  }

  /// Table 1, X axis (heavy table, stiff nut, 255 Hz mode).
  [[nodiscard]] static BallScrewParams x_axis() noexcept {
    BallScrewParams p;
    p.table_mass = 17.5;
    p.stiffness = 4.5e7;
    p.nut_damping = 2300.0;
    p.motor_viscous = 0.00100;
    p.set_lugre(0.090, 0.1e-6);
    p.laser.seed = 11;
    return p;
  }
  /// Table 1, Y axis (light table, soft well-damped nut).
  [[nodiscard]] static BallScrewParams y_axis() noexcept {
    BallScrewParams p = x_axis();
    p.table_mass = 3.57;
    p.stiffness = 8.3e5;
    p.nut_damping = 1700.0;
    p.motor_viscous = 0.00097;
    p.set_lugre(0.046, 0.1e-6);
    p.laser.seed = 13;
    return p;
  }
  /// The LuGre pre-sliding table displacement [m] that set_lugre was given (the inverse of
  /// pre_sliding_stiffness); 0 for a model without bristles.
  [[nodiscard]] double pre_sliding() const noexcept {
    return friction.model == FrictionModel::lugre && friction.sigma0 > 0.0
               ? friction.coulomb / friction.sigma0 * screw_radius()
               : 0.0;
  }
  /// LuGre friction at the motor: Coulomb torque tc [N m], pre-sliding table displacement
  /// `pre` [m] (sigma0 = tc / (pre / r)), critically damped bristles (sigma1 = 2 sqrt(sigma0 J)).
  void set_lugre(double tc, double pre) noexcept {
    friction.model = FrictionModel::lugre;
    friction.coulomb = friction.breakaway = tc;
    friction.sigma0 = pre_sliding_stiffness(tc, pre, lead);
    friction.sigma1 = 2.0 * std::sqrt(friction.sigma0 * inertia);
  }
  /// Coulomb stick-slip at the motor (the pessimistic case of docs/design_notes.md).
  void set_coulomb(double tc) noexcept {
    friction = FrictionParams{.model = FrictionModel::coulomb, .coulomb = tc, .breakaway = tc};
  }
  /// LuGre sigma0 [N m/rad] giving a pre-sliding table displacement `pre` [m] at torque Tc.
  [[nodiscard]] static double pre_sliding_stiffness(double tc, double pre, double lead_m) noexcept {
    return tc / (pre / (lead_m / 6.283185307179586));
  }

  /// The fields, what the model can simulate, then friction, disturbance and laser (an error there
  /// names that struct).
  [[nodiscard]] ErrorInfo check() const noexcept {
    ErrorInfo e = check_fields(*this);
    if (is_error(e.status)) return e;
    // what the model can simulate: the nut mode resolved by one integration step (omega dt <= 1)
    const double r = screw_radius(), m = 1.0 / (1.0 / table_mass + r * r / inertia);
    if (!(std::sqrt(stiffness / m) * period / substeps <= 1.0))
      return field_error<BallScrewParams>(Status::out_of_range, "stiffness");
    if (e = friction.check(); is_error(e.status)) return e;
    if (e = disturbance.check(); is_error(e.status)) return e;
    return laser.check();
  }
  [[nodiscard]] Status validate() const noexcept { return check().status; }
};

class BallScrew {
 public:
  BallScrew() noexcept { (void)set_params(BallScrewParams::x_axis()); }

  Status set_params(const BallScrewParams& p) noexcept {
    const Status s = p.validate();
    if (is_error(s)) return s;
    p_ = p;
    r_ = p.screw_radius();
    (void)friction_.set_params(p.friction);
    (void)dist_.set_params(p.disturbance);
    (void)laser_.set_params(p.laser);
    reset();
    return s;
  }
  [[nodiscard]] const BallScrewParams& params() const noexcept { return p_; }

  /// At rest with the table at x0 and the nut unloaded.
  void reset(double x0 = 0.0) noexcept {
    x_ = x0;
    theta_ = x0 / r_;
    omega_ = v_ = current_ = t_ = 0.0;
    delay_.reset();
    friction_.reset();
    dist_.reset();
    laser_.reset();
    measure();
  }

  /// Apply the current command of this sample [A] and advance one period.
  /// Returns the laser reading of the table position at the next sample.
  double step(double current_cmd) noexcept {
    const double u = delay_.push(current_cmd, p_.delay_samples);
    current_ = u > p_.current_limit ? p_.current_limit : (u < -p_.current_limit ? -p_.current_limit : u);
    dist_.new_period();
    const double dt = p_.period / p_.substeps;
    const double torque = p_.torque_constant * current_;
    for (int i = 0; i < p_.substeps; ++i) {
      const double fn = p_.stiffness * (r_ * theta_ - x_) + p_.nut_damping * (r_ * omega_ - v_);
      const double applied = torque - r_ * fn - p_.motor_viscous * omega_;
      omega_ = friction_.advance(omega_, applied, p_.inertia, dt).v;
      v_ += (fn + dist_.external(x_, t_)) / p_.table_mass * dt;
      theta_ += omega_ * dt;
      x_ += v_ * dt;
      t_ += dt;
    }
    measure();
    return laser_reading_;
  }

  [[nodiscard]] double table_position() const noexcept { return x_; }      ///< true [m]
  [[nodiscard]] double table_velocity() const noexcept { return v_; }      ///< true [m/s]
  [[nodiscard]] double motor_angle() const noexcept { return theta_; }     ///< true [rad]
  [[nodiscard]] double motor_velocity() const noexcept { return omega_; }  ///< true [rad/s]
  /// Motor velocity as table-equivalent linear velocity r*omega [m/s].
  [[nodiscard]] double motor_linear_velocity() const noexcept { return r_ * omega_; }
  [[nodiscard]] double laser() const noexcept { return laser_reading_; }  ///< measured [m]
  /// Motor encoder angle as table-equivalent position r*theta, quantised [m].
  [[nodiscard]] double motor_position_measured() const noexcept { return encoder_reading_; }
  [[nodiscard]] double current() const noexcept { return current_; }  ///< applied [A]
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] const Friction& friction() const noexcept { return friction_; }

 private:
  void measure() noexcept {
    laser_reading_ = laser_.measure(x_);
    const double q = p_.encoder_counts_per_rev > 0.0 ? p_.lead / p_.encoder_counts_per_rev : 0.0;
    encoder_reading_ = quantize(r_ * theta_, q);
  }

  BallScrewParams p_{};
  double r_{2e-3 / 6.283185307179586};
  Friction friction_{};
  Disturbance dist_{};
  Sensor laser_{};
  CommandDelay delay_{};
  double x_{0.0}, v_{0.0}, theta_{0.0}, omega_{0.0}, current_{0.0}, t_{0.0};
  double laser_reading_{0.0}, encoder_reading_{0.0};
};

}  // namespace ptp::sim
