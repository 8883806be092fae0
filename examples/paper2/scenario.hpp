// SPDX-License-Identifier: MIT
// Paper 2 scenarios on the simulated XY ball-screw table (host code: ptp_paper2 and the tests).
//
// Controller units: position in um, time in ms, so rates are um/ms = mm/s and the current is
// in A. Q15.16 then holds errors and increments of +-32 mm with 1.5e-5 um (0.015 nm) resolution.
// Absolute positions are ptp::Position counts of each sensor (the laser's 1.24 nm on the table,
// the motor encoder's lead / 2^20 for the velocity): the queue scales them to um
// (Units::scaled), the references come from ptp::PeriodicGenerator and ptp::PathGenerator, and
// Machine::origin_m puts the axes anywhere on their travel without changing a number the blocks
// see. The X and Y axes are stacked as an XY table, each on its own BallScrew model, both run by
// the SAME parameter set (paper 2). The conditional notch is used on X only (paper: Y is stiff
// enough).
#pragma once

#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/periodic_generator.hpp>
#include <ptp/axis/position.hpp>
#include <ptp/axis/position_rate.hpp>
#include <ptp/axis/reference.hpp>
#include <ptp/core/params.hpp>
#include <ptp/design/nctf_design.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/paper2/jump_gate.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>
#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/metrics.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>
#include "../common/checked.hpp"

namespace paper2 {

inline constexpr double kT = 0.2;          // ms (5 kHz)
inline constexpr std::size_t kNct = 256;   // NCT grid points
using Q16 = ptp::fixed<std::int32_t, 16>;  // Q15.16
inline double um(double m) { return m * 1e6; }

enum class Friction { lugre, coulomb };
enum class Ctrl { nctf, cm_nctf, pid };
inline const char* name(Ctrl c) { return c == Ctrl::nctf ? "nctf" : c == Ctrl::cm_nctf ? "cm_nctf" : "pid"; }

/// The current limit u_s of amplifier and controller: not stated in the paper. 6 A reproduces
/// square C's 530 um corner errors (Table 8); with 3 A they double (docs/paper2.md).
inline constexpr double kCurrentLimit = 6.0;

/// The machine a design is for: the two axes of the XY table and the loop rate. Machine::paper
/// is Table 1 at 5 kHz; ptp_paper2 reads any other from `loop.*` and `plant.*` keys
/// (machine_keys.hpp, docs/paper2.md "On your machine"). The plants' own `period` is always the
/// loop's: there is one clock.
struct Machine {
  double loop_hz{1000.0 / kT};
  ptp::sim::BallScrewParams x{}, y{};
  // where on their travel both axes work: the sensors' counts at the plants' zero are this
  // length in their counts (the plants' physics do not change, only the counts do)
  double origin_m{0.0};
  [[nodiscard]] double T() const { return 1000.0 / loop_hz; }  // ms
  /// The laser's count and the motor encoder's count of an axis, in um (an ideal sensor: 1e-6 um).
  [[nodiscard]] double laser_count_um(bool x_axis) const {
    const double r = (x_axis ? x : y).laser.resolution;
    return r > 0.0 ? r * 1e6 : 1e-6;
  }
  [[nodiscard]] double motor_count_um(bool x_axis) const {
    const auto& p = x_axis ? x : y;
    return p.encoder_counts_per_rev > 0.0 ? p.lead / p.encoder_counts_per_rev * 1e6 : 1e-6;
  }
  /// A reading in m from the plant's zero as that sensor's absolute position.
  [[nodiscard]] ptp::Position laser_position(bool x_axis, double m) const {
    return counts_at(origin_m * 1e6, laser_count_um(x_axis)) + counts(m * 1e6, laser_count_um(x_axis));
  }
  [[nodiscard]] ptp::Position motor_position(bool x_axis, double m) const {
    return counts_at(origin_m * 1e6, motor_count_um(x_axis)) + counts(m * 1e6, motor_count_um(x_axis));
  }
  /// The laser's origin: where the reference's 0 lies.
  [[nodiscard]] ptp::Position laser_origin(bool x_axis) const {
    return counts_at(origin_m * 1e6, laser_count_um(x_axis));
  }
  static ptp::Position counts_at(double um_, double count_um) {
    return ptp::Position::from_counts(static_cast<std::int64_t>(std::llround(um_ / count_um)));
  }
  static ptp::Displacement counts(double um_, double count_um) {
    return ptp::Displacement::from_double(std::nearbyint(um_ / count_um));  // a quantised reading
  }
  [[nodiscard]] ptp::sim::BallScrewParams axis(bool x_axis) const {
    auto p = x_axis ? x : y;
    p.period = 1e-3 * T();
    return p;
  }
  [[nodiscard]] std::size_t samples(double ms) const {
    return static_cast<std::size_t>(std::lround(ms / T()));
  }
  [[nodiscard]] static Machine paper(Friction f, double current_limit = kCurrentLimit) {
    Machine m;
    m.x = ptp::sim::BallScrewParams::x_axis();
    m.y = ptp::sim::BallScrewParams::y_axis();
    for (auto* p : {&m.x, &m.y}) {
      if (f == Friction::coulomb) p->set_coulomb(p->friction.coulomb);
      p->current_limit = current_limit;
    }
    return m;
  }
};

inline ptp::sim::BallScrewParams axis_params(bool x_axis, Friction f, double current_limit = kCurrentLimit) {
  return Machine::paper(f, current_limit).axis(x_axis);
}

// ---------------------------------------------------------------------------------------------
// The design procedure of Sec. 3.2, run on the simulated plant
struct StepReport {
  std::string step;  // "I" ... "IV", "check"
  ptp::Status status{ptp::Status::not_ready};
  double confidence{0};  // 0..1 where the step estimates something (IV: the two estimates' agreement)
  std::string message;   // what was found, or why the step failed and what to do
};
struct Design {
  Machine machine{};
  ptp::NctfControllerParams<kNct> params{};  // NCT + PI (+ notch for X)
  double K{0}, alpha_fit{0}, kpu{0}, margin{0};
  std::array<double, 2> kpu_x{}, kpu_y{};  // {20 um step, 0.1 um step}
  double notch_hz{0}, d_micro{0};
  ptp::design::ModeEstimate mode{};  // step IV's estimate of the nut mode
  ptp::Status status{ptp::Status::not_ready};
  std::vector<StepReport> steps;  // one per design step and the check in motion, in order
  std::string failure;            // empty, or the step that stopped the procedure and why
  // the PI-D baseline of the paper (Fig. 7), in um / ms / A, scaled to the machine (pid_for)
  ptp::PidAntiWindupParams pid{.kp = 0.297,
                               .ki_per_s = 15.83,
                               .kd = 1.47,
                               .output_limit = kCurrentLimit,
                               .sample_rate_hz = 1000.0 / kT};
  double pid_scale{1.0};
  bool gate_jumps{true};  // CM-NCTF gets its reference rate through a ptp::JumpGate
};

struct DesignChoices {
  double chord_slope{0.05};  // m = alpha [1/ms] (50 1/s; docs/design_notes.md: 50-100 1/s)
  double zeta{2.0};          // eq. 3 damping (zeta 1 at margin 2 limit-cycles in the pre-sliding range)
  // KP = K_Pu / margin: with 2, CM's one-sample step impulse overshoots 100 nm steps by ~115 nm
  double margin{4.0};
  double step_current{2.0};        // A, open-loop step for the NCT (top speed > fastest reference rate)
  double step_ms{150.0};           // ms before the drive is cut
  double zeta_notch{1.0};          // docs/design_notes.md: ~1 with rest gating (paper: 3)
  double notch_dwell_ms{20.0};     // the on-conditions must hold this long: not mid-transient
  double u_s{kCurrentLimit};       // A, controller output limit (and the plant's, see axis_params)
  bool nct_from_y{true};           // the paper's NCT came from ref. [29]'s mechanism: the Y axis
  bool check{true};                // check the controller in motion after designing (and adapt the margin)
  double fastest_rate_mm_s{31.4};  // the fastest reference rate to be tracked (5 mm at 1 Hz)
  bool gate_jumps{true};  // CM: a jump's one-sample rate is not fed forward (ptp::JumpGate; false: the paper)
  double notch_hz{
      0.0};  // Hz, the nut mode when the user knows it (notch.freq_hz): step IV takes it; 0: measure

  // The `design.*` keys of ptp_paper2 and their table in docs/paper2.md ("Parameters",
  // `ptp_paper2 --keys`). notch_hz is set by notch.freq_hz, not a key of its own.
  static constexpr const char* block = "DesignChoices";
  static constexpr const char* reference_doc = "docs/paper2.md, Parameters";
  static constexpr auto fields() noexcept {
    using ptp::field;
    using D = DesignChoices;
    return std::tuple{
        field("chord_slope", &D::chord_slope, "1/ms",
              "the NCT's slope m = alpha near the origin (0.05: 50 1/s)")
            .greater_than(0)
            .at_most(1000),
        field("zeta", &D::zeta, "", "eq. 3 damping").greater_than(0).at_most(100),
        field("margin", &D::margin, "", "gain margin: KP = K_Pu / margin").greater_than(1).at_most(1000),
        field("step_current", &D::step_current, "A", "the open-loop step of step I").greater_than(0),
        field("step_ms", &D::step_ms, "ms", "how long the step drives before the drive is cut")
            .greater_than(0)
            .at_most(60000),
        field("zeta_notch", &D::zeta_notch, "", "the notch's damping").greater_than(0).at_most(100),
        field("notch_dwell_ms", &D::notch_dwell_ms, "ms", "how long the notch's on-conditions must hold")
            .at_least(0)
            .at_most(60000),
        field(
            "u_s", &D::u_s, "A",
            "controller output limit; default: the plant's current_limit, above which it is an error naming "
            "both keys")
            .greater_than(0),
        field("nct_from_y", &D::nct_from_y, "", "build the NCT from the Y axis (false: from X)"),
        field("check", &D::check, "",
              "check the controller in motion after designing; lower the gain when a step fails"),
        field("gate_jumps", &D::gate_jumps, "",
              "CM-NCTF takes its reference rate through a ptp::JumpGate: a jump's one-sample rate is not fed "
              "forward (false: the paper's law)"),
        field("fastest_rate_mm_s", &D::fastest_rate_mm_s, "mm/s",
              "the fastest reference rate: step I warns when the NCT's top speed is below it")
            .greater_than(0)};
  }
};

/// A number for a message: 4 significant digits.
inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// Velocity from the motor encoder by backward difference [um/ms].
struct EncoderVelocity {
  double T{kT};
  double prev{0};
  bool primed{false};
  double step(double enc_um) {
    const double v = primed ? (enc_um - prev) / T : 0.0;
    prev = enc_um;
    primed = true;
    return v;
  }
};

/// The paper's PI-D gains, scaled by a stated rule so that every comparison is like with like:
/// the gains grow with the torque the motor needs per unit of acceleration, (J + M r^2) / Km,
/// taken on the axis that needs the most (one parameter set serves both axes), relative to
/// Table 1's X axis. On a rigid-body model this keeps the PI-D's closed-loop poles where the
/// paper's gains put them. The sample rate is the machine's.
inline void pid_for(const Machine& m, Design& d) {
  const auto need = [](const ptp::sim::BallScrewParams& p) {
    const double r = p.screw_radius();
    return (p.inertia + p.table_mass * r * r) / p.torque_constant;
  };
  const auto x0 = ptp::sim::BallScrewParams::x_axis(), y0 = ptp::sim::BallScrewParams::y_axis();
  d.pid_scale = std::max(need(m.x), need(m.y)) / std::max(need(x0), need(y0));
  d.pid.kp = 0.297 * d.pid_scale;
  d.pid.ki_per_s = 15.83 * d.pid_scale;
  d.pid.kd = 1.47 * d.pid_scale;
  d.pid.sample_rate_hz = m.loop_hz;
}

// ---------------------------------------------------------------------------------------------
// One axis under one controller, any scalar type: what the firmware of one axis does. The
// reference and the sensors are absolute positions in counts; the queue forms the error and the
// reference rate in integers, the motor encoder's difference gives the velocity.
template <class T>
class AxisController {
 public:
  using Queue = ptp::LookaheadQueue<T, 2, 0, ptp::Units::scaled>;
  AxisController(Ctrl c, const Design& d, bool x_axis) : c_(c) {
    auto p = d.params;
    p.use_notch = x_axis && d.params.use_notch;
    ptp_examples::configure(cm_, p);
    ptp_examples::configure(conv_, p);
    ptp_examples::configure(pid_, d.pid);
    ptp_examples::configure(gate_, ptp::JumpGateParams{});
    gated_ = d.gate_jumps && c == Ctrl::cm_nctf;
    const double Tm = d.machine.T();
    ptp_examples::require(q_.set_params({.units_per_count = d.machine.laser_count_um(x_axis)}),
                          "the laser's counts");
    ptp_examples::configure(vel_, {.rate_per_count = d.machine.motor_count_um(x_axis) / Tm});
    rate_scale_ = ptp::from_double<T>(1.0 / Tm);
  }
  /// At rest: the reference at x_r(0), the motor encoder at `motor`.
  void prime(ptp::Position xr0, ptp::Position motor) {
    q_.prime(xr0);
    vel_.reset();
    (void)vel_.step(motor);
  }
  /// x_r(k), the laser's reading, the motor encoder's reading -> the current [A].
  double step(ptp::Position xr, ptp::Position x, ptp::Position motor) {
    (void)q_.push(xr);
    bool sat = false;
    const T e = q_.error(x, sat);
    const T rate = q_.increment(0) * rate_scale_;
    const T v = vel_.step(motor);
    e_ = ptp::to_double(e);
    rate_ = ptp::to_double(rate);
    v_ = ptp::to_double(v);
    switch (c_) {
      case Ctrl::cm_nctf:
        return ptp::to_double(cm_.step(e, gated_ ? gate_.step(rate) : rate, v));
      case Ctrl::nctf:
        return ptp::to_double(conv_.step(e, rate, v));
      case Ctrl::pid:
        return ptp::to_double(pid_.step(e, v));
    }
    return 0.0;
  }
  [[nodiscard]] bool notch_active() const {
    return c_ == Ctrl::cm_nctf ? cm_.notch().active() : conv_.notch().active();
  }
  /// What the last step gave the controller: the error [um], the reference rate and the
  /// velocity [um/ms] (the JumpGate, for CM-NCTF, comes after the rate).
  [[nodiscard]] double error() const { return e_; }
  [[nodiscard]] double rate() const { return rate_; }
  [[nodiscard]] double velocity() const { return v_; }

 private:
  Ctrl c_;
  ptp::NctfController<T, kNct, ptp::nctf::ContinuousMotion> cm_;
  ptp::NctfController<T, kNct, ptp::nctf::Conventional> conv_;
  ptp::PidAntiWindup<T> pid_;
  ptp::JumpGate<T> gate_;
  Queue q_;
  ptp::PositionRate<T> vel_;
  T rate_scale_{};
  double e_{0.0}, rate_{0.0}, v_{0.0};
  bool gated_{false};
};

struct XYTrace {
  std::vector<double> t, xr, yr, x, y, ux, uy;  // ms, um, A
  std::vector<double> vx;                       // the X controller's velocity input, um/ms
  std::vector<double> ex, rate_x;               // its error [um] and reference rate [um/ms] inputs
  std::vector<double> xr_counts, x_counts;      // X's reference and laser in counts from its origin
};

/// Reference of one axis: position at time t [ms] (um from the axis's origin), and the same
/// stepped in counts by the generators the firmware uses.
struct AxisRef {
  enum Kind { sine, triangle, step, hold } kind{hold};
  ptp::Sine s{};
  ptp::Triangle tri{};
  double from{0}, to{0}, t_step{0};
  [[nodiscard]] double at(double t) const {
    switch (kind) {
      case sine:
        return s.at(t).x;
      case triangle:
        return tri.at(t).x;
      case step:
        return t >= t_step ? to : from;
      case hold:
        return from;
    }
    return 0;
  }
};
/// An AxisRef in counts from `origin`, one sample per next(): a PeriodicGenerator for the sine
/// and the triangle; a step jumps between two exact positions.
class AxisSource {
 public:
  AxisSource(const AxisRef& r, ptp::Position origin, double count_um, double Tm)
      : r_(r), origin_(origin), count_um_(count_um), Tm_(Tm) {
    const ptp::SamplingParams smp{.counts_per_unit = 1.0 / count_um, .period = Tm};
    if (r.kind == AxisRef::sine) ptp_examples::require(gen_.plan(r.s, origin, smp), "the sine's generator");
    if (r.kind == AxisRef::triangle)
      ptp_examples::require(gen_.plan(r.tri, origin, smp), "the triangle's generator");
  }
  ptp::Position next() {
    const double t = static_cast<double>(k_++) * Tm_;
    if (r_.kind == AxisRef::sine || r_.kind == AxisRef::triangle) return gen_.step();
    return origin_ + ptp::Displacement::from_double(r_.at(t) / count_um_);
  }

 private:
  AxisRef r_;
  ptp::Position origin_;
  double count_um_, Tm_;
  ptp::PeriodicGenerator gen_;
  std::size_t k_{0};
};

/// Run the XY table of the design's machine for `duration` ms; the reference rate is the
/// backward difference of the reference, like the measured velocity (so a step gives the
/// one-sample impulse of Fig. 14).
template <class T>
XYTrace run_xy(const Design& d, Ctrl c, const AxisRef& rx, const AxisRef& ry, double duration,
               double* notch_on_fraction = nullptr) {
  const Machine& m = d.machine;
  const double Tm = m.T();
  ptp::sim::BallScrew bx, by;
  ptp_examples::require(bx.set_params(m.axis(true)), "X axis plant");
  ptp_examples::require(by.set_params(m.axis(false)), "Y axis plant");
  bx.reset(rx.at(0.0) * 1e-6);
  by.reset(ry.at(0.0) * 1e-6);
  AxisController<T> cx(c, d, true), cy(c, d, false);
  AxisSource sx(rx, m.laser_origin(true), m.laser_count_um(true), Tm),
      sy(ry, m.laser_origin(false), m.laser_count_um(false), Tm);
  const ptp::Position px0 = sx.next(), py0 = sy.next();  // x_r(0): the axes start at rest there
  cx.prime(px0, m.motor_position(true, bx.motor_position_measured()));
  cy.prime(py0, m.motor_position(false, by.motor_position_measured()));
  XYTrace tr;
  std::size_t on = 0;
  const std::size_t n = m.samples(duration);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * Tm;
    const ptp::Position px = k == 0 ? px0 : sx.next(), py = k == 0 ? py0 : sy.next();
    const double ux =
        cx.step(px, m.laser_position(true, bx.laser()), m.motor_position(true, bx.motor_position_measured()));
    const double uy = cy.step(py, m.laser_position(false, by.laser()),
                              m.motor_position(false, by.motor_position_measured()));
    on += cx.notch_active() ? 1u : 0u;
    tr.t.push_back(t);
    tr.xr.push_back((px - m.laser_origin(true)).to_double() * m.laser_count_um(true));
    tr.yr.push_back((py - m.laser_origin(false)).to_double() * m.laser_count_um(false));
    tr.x.push_back(um(bx.laser()));
    tr.y.push_back(um(by.laser()));
    tr.vx.push_back(cx.velocity());
    tr.ex.push_back(cx.error());
    tr.rate_x.push_back(cx.rate());
    tr.xr_counts.push_back((px - m.laser_origin(true)).to_double());
    tr.x_counts.push_back((m.laser_position(true, bx.laser()) - m.laser_origin(true)).to_double());
    tr.ux.push_back(ux);
    tr.uy.push_back(uy);
    (void)bx.step(ux);
    (void)by.step(uy);
  }
  if (notch_on_fraction != nullptr) *notch_on_fraction = static_cast<double>(on) / static_cast<double>(n);
  return tr;
}

struct Contour {
  double max_x_um{0}, max_y_um{0}, radial_um{0}, overshoot_um{0};
};
/// Errors e(k) = x_r(k) - x(k), as the controller sees them, over [from, to) ms.
inline Contour contour(const XYTrace& tr, double from, double to, double radius, double square_amp = 0.0) {
  std::vector<double> ex, ey, x, y;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    if (tr.t[k] < from || tr.t[k] >= to) continue;
    ex.push_back(tr.xr[k] - tr.x[k]);
    ey.push_back(tr.yr[k] - tr.y[k]);
    x.push_back(tr.x[k]);
    y.push_back(tr.y[k]);
  }
  Contour c;
  c.max_x_um = ptp::sim::max_abs(ex);
  c.max_y_um = ptp::sim::max_abs(ey);
  if (radius > 0) c.radial_um = ptp::sim::max_radial_error(x, y, radius);
  if (square_amp > 0) c.overshoot_um = ptp::sim::square_overshoot(x, y, square_amp);
  return c;
}

struct StepResult {
  double overshoot_um{0}, settle_ms{0};
  // the largest fall back from the running maximum after the step (0: monotone). Not only after
  // reaching 90 %: a ring that stays below 90 % is not smooth either.
  double dip_um{0};
};
/// Step of `size` um on one axis (the other holds): overshoot and the time after the step until
/// the error stays within `band` (a fraction of the step).
template <class T>
StepResult run_step(const Design& d, Ctrl c, bool x_axis, double size, double duration, double band,
                    XYTrace* keep = nullptr) {
  AxisRef s{AxisRef::step, {}, {}, 0.0, size, 10.0}, h{AxisRef::hold, {}, {}, 0.0, 0.0, 0.0};
  const XYTrace tr = x_axis ? run_xy<T>(d, c, s, h, duration) : run_xy<T>(d, c, h, s, duration);
  const auto& pos = x_axis ? tr.x : tr.y;
  std::vector<double> after, e;
  for (std::size_t k = 0; k < pos.size(); ++k)
    if (tr.t[k] >= 10.0) {
      after.push_back(pos[k]);
      e.push_back(size - pos[k]);
    }
  StepResult r;
  r.overshoot_um = ptp::sim::overshoot(after, 0.0, size);
  r.settle_ms = ptp::sim::settle_time(e, d.machine.T(), 0.0, band * std::fabs(size));
  double peak = after.empty() ? 0.0 : after.front();
  for (double x : after) {
    peak = std::max(peak, x);
    r.dip_um = std::max(r.dip_um, peak - x);
  }
  if (keep != nullptr) *keep = tr;
  return r;
}

// ---------------------------------------------------------------------------------------------
// The design procedure of Sec. 3.2 on a machine: every step reports a status (and a confidence
// where it estimates something); the procedure stops at the first step that fails, with a
// message, instead of producing a controller from a failed estimate. Every duration is a time.
inline Design run_design(const Machine& m, const DesignChoices& c = {}) {
  Design d;
  d.machine = m;
  d.gate_jumps = c.gate_jumps;
  const double Tm = m.T(), fs = m.loop_hz;
  const auto fail = [&](const char* step, ptp::Status st, const std::string& why) {
    d.steps.push_back({step, st, 0.0, why});
    d.failure = std::string("step ") + step + ": " + why;
    d.status = ptp::is_error(st) ? st : ptp::Status::inconsistent;
    return d;
  };
  const auto plant_ok = [&](const ptp::sim::BallScrewParams& p, ptp::sim::BallScrew& b) {
    return ptp::is_ok(b.set_params(p));
  };
  // I: open-loop step, then the drive cut: free deceleration -> NCT; eq. 1 fit -> K
  ptp::sim::BallScrew ol;
  if (!plant_ok(m.axis(!c.nct_from_y), ol))
    return fail("I", ptp::Status::invalid_parameter, "the plant's parameters are rejected");
  std::vector<double> x, v;
  EncoderVelocity ev{Tm};
  const std::size_t n_on = m.samples(c.step_ms), n_coast = m.samples(2000.0);
  for (std::size_t k = 0; k < n_on + n_coast; ++k) {
    (void)ol.step(k < n_on ? c.step_current : 0.0);
    x.push_back(um(ol.laser()));
    v.push_back(ev.step(um(ol.motor_position_measured())));
  }
  const auto step1 = ptp::design::nct_from_step<kNct>(x.data(), v.data(), x.size(), 0, n_on, Tm,
                                                      c.step_current, c.chord_slope);
  if (ptp::is_error(step1.status))
    return fail("I", step1.status,
                step1.status == ptp::Status::not_ready
                    ? std::string(step1.why) + " (raise design.step_current or design.step_ms)"
                    : std::string(step1.why));
  d.params.nct = step1.nct;
  d.K = step1.K;
  d.alpha_fit = step1.alpha_fit;
  const double top = step1.top_speed;
  d.steps.push_back(
      {"I", top >= c.fastest_rate_mm_s ? ptp::Status::ok : ptp::Status::warn_convergence_bound,
       std::min(1.0, top / c.fastest_rate_mm_s),
       "NCT top speed " + num(top) + " mm/s" +
           (top >= c.fastest_rate_mm_s ? ""
                                       : " is below the fastest reference rate: raise design.step_current")});
  // II: ultimate proportional gain: P-only NCTF; sustained oscillation = the current swinging
  // over more than a quarter of +-u_s in the last 100 ms of a 1 s run. In the macro range (a
  // 20 um step) and in the micro-dynamic range (0.1 um, on the pre-sliding spring); the smallest.
  double step_um = 20.0;
  bool on_x = true;
  const std::size_t n_run = m.samples(1000.0), n_watch = m.samples(900.0);
  const auto oscillates = [&](double kp) {
    ptp::sim::BallScrew b;
    ptp_examples::require(b.set_params(m.axis(on_x)), "axis plant");
    ptp::NctfController<double, kNct> ctl;
    ptp::NctfControllerParams<kNct> p;
    p.nct = d.params.nct;
    p.pi = {.kp = kp, .ki_per_s = 0.0, .output_limit = c.u_s, .sample_rate_hz = fs};
    ptp_examples::configure(ctl, p);
    EncoderVelocity e{Tm};
    double lo = 1e9, hi = -1e9;
    for (std::size_t k = 0; k < n_run; ++k) {
      const double u = ctl.step(step_um - um(b.laser()), 0.0, e.step(um(b.motor_position_measured())));
      (void)b.step(u);
      if (k >= n_watch) {
        lo = std::min(lo, u);
        hi = std::max(hi, u);
      }
    }
    return hi - lo > 0.25 * 2 * c.u_s;
  };
  constexpr double kp_lo = 0.05, kp_hi = 200.0;
  for (bool axis : {true, false}) {
    on_x = axis;
    step_um = 20.0;
    const double macro = ptp::design::ultimate_gain(oscillates, kp_lo, kp_hi, 24);
    step_um = 0.1;
    const double micro = ptp::design::ultimate_gain(oscillates, kp_lo, kp_hi, 24);
    (axis ? d.kpu_x : d.kpu_y) = {macro, micro};
  }
  d.kpu = std::min({d.kpu_x[0], d.kpu_x[1], d.kpu_y[0], d.kpu_y[1]});
  const double kpu_max = std::max({d.kpu_x[0], d.kpu_x[1], d.kpu_y[0], d.kpu_y[1]});
  if (kpu_max > 0.999 * kp_hi || d.kpu < 1.001 * kp_lo)
    return fail("II", ptp::Status::not_ready,
                "a run did not change from stable to oscillating between KP " + num(kp_lo) + " and " +
                    num(kp_hi) + ": no ultimate gain (check the plant and design.u_s)");
  d.steps.push_back({"II", ptp::Status::ok, 1.0, "K_Pu " + num(d.kpu)});
  // III: eq. 3 with alpha = m and the eq. 5 check
  const auto gains = [&](double margin) {
    const auto g = ptp::design::pi_gains_from_kpu(d.K, c.chord_slope, c.zeta, d.kpu, margin);
    d.params.pi = {.kp = g.kp, .ki_per_s = g.ki * 1e3, .output_limit = c.u_s, .sample_rate_hz = fs};
    d.margin = margin;
    return g.status;
  };
  if (const ptp::Status g = gains(c.margin); ptp::is_error(g))
    return fail("III", g, "eq. 3 / eq. 5: the PI gains are not valid for this K_Pu, K and chord");
  d.steps.push_back({"III", ptp::Status::ok, 1.0, "KP = K_Pu / " + num(c.margin)});
  // IV: the nut mode from the X axis's open-loop step: the deflection (laser minus motor side)
  // after the onset, ptp::design::nut_mode_from_step (its choices: NctfProcedure).
  ptp::sim::BallScrew ox;
  if (!plant_ok(m.axis(true), ox))
    return fail("IV", ptp::Status::invalid_parameter, "the X plant is rejected");
  std::vector<double> defl;
  const std::size_t k_on = m.samples(2.0), n_rec = m.samples(ptp::design::NctfProcedure::mode_window_ms);
  for (std::size_t k = 0; k <= k_on + n_rec; ++k) {
    (void)ox.step(k >= k_on ? c.step_current : 0.0);
    if (k > k_on) defl.push_back(um(ox.laser() - ox.motor_position_measured()));
  }
  const double count_um = std::max(m.laser_count_um(true), m.motor_count_um(true));
  const auto step4 = ptp::design::nut_mode_from_step(defl.data(), defl.size(), fs, count_um);
  d.mode = step4.mode;
  using Proc = ptp::design::NctfProcedure;
  const std::string found = " (" + num(d.mode.crossings_hz) + " Hz by zero crossings, " +
                            num(d.mode.spectral_hz) + " Hz by the spectrum, searched " +
                            num(Proc::mode_f_min_hz) + "-" + num(Proc::mode_f_max_fraction * fs) + " Hz)";
  if (c.notch_hz > 0.0) {  // given: the estimate is reported, not used
    d.mode.freq_hz = c.notch_hz;
    d.mode.status = ptp::Status::ok;
    d.mode.confidence = 1.0;
  } else if (d.mode.status == ptp::Status::inconsistent) {
    return fail("IV", ptp::Status::inconsistent,
                std::string(step4.why) + found +
                    ": redo the open-loop step (longer, larger current) or give the mode as notch.freq_hz");
  } else if (ptp::is_error(step4.status)) {
    return fail("IV", step4.status,
                "the step's deflection swings " + num(d.mode.amplitude) + " um (" + num(step4.swing_counts) +
                    " sensor counts), a mode, yet none was estimated" + found +
                    ": redo the open-loop step (a longer record, a larger current) or give the mode as "
                    "notch.freq_hz");
  }
  d.params.use_notch = ptp::is_ok(d.mode.status);
  d.notch_hz = d.mode.freq_hz;
  d.d_micro = Proc::d_micro_per_swing * d.mode.amplitude;
  d.params.notch = {
      .freq_hz = d.params.use_notch ? d.notch_hz : 0.25 * fs,
      .zeta = c.zeta_notch,
      .sample_rate_hz = fs,
      .d_micro = d.params.use_notch ? d.d_micro : 0.0,
      .hysteresis = 0.5,
      .require_rest = true,
      .rest_rate = 1e-6,
      .fade_samples = 16,
      .dwell_samples = static_cast<std::uint16_t>(std::min<std::size_t>(m.samples(c.notch_dwell_ms), 65535))};
  d.steps.push_back({"IV", d.mode.status, d.mode.confidence,
                     d.params.use_notch ? "nut mode " + num(d.notch_hz) + " Hz" +
                                              (c.notch_hz > 0.0 ? " (notch.freq_hz)" : "") + ", d_micro " +
                                              num(d.d_micro) + " um"
                                        : "no mode in the step's deflection (a swing of " +
                                              num(step4.swing_counts) + " sensor counts): no notch"});
  pid_for(m, d);
  d.pid.output_limit = c.u_s;
  d.status = ptp::Status::ok;
  if (!c.check) return d;
  // The check in motion: the designed CM-NCTF on the model, on steps in both ranges and both
  // axes, and on circle B. It must not overshoot a step by more than 5 %, settle (5 % band)
  // within 300 ms, and stay within 25 % of circle B's radius (a limit cycle on the pre-sliding
  // spring reaches ~40 %; Coulomb stick-slip gives 11 %). If a step fails, the gain was too
  // high for this machine: KP = K_Pu / margin is lowered (margin x 1.5, at most twice) and III
  // and the check are redone; if it still fails, the procedure stops and says so.
  // The sweep's criteria are checked too (one verdict for a single run and --sweep): the 100 nm
  // step's fall-back (at most 5 nm: smooth, Fig. 14; our law's) and the 5 mm circle at 0.5 Hz, where
  // CM-NCTF must beat conventional NCTF 50 times over. A limit cycle at the nut mode (a heavier
  // table) shows there first; like a failed step it lowers the gain.
  for (int attempt = 0;; ++attempt) {
    std::string worst_what;
    double worst_margin = 1e9;  // criterion / measured: >= 1 passes
    const auto judge = [&](double ratio, const std::string& what) {
      if (ratio < worst_margin) {
        worst_margin = ratio;
        worst_what = what;
      }
    };
    for (const double size : {0.1, 1000.0})
      for (const bool ax : {true, false}) {
        const StepResult r = run_step<double>(d, Ctrl::cm_nctf, ax, size, 310.0, 0.05);
        const std::string what = std::string(size < 1.0 ? "100 nm" : "1 mm") + " step on " + (ax ? "X" : "Y");
        judge((0.05 * size) / std::max(r.overshoot_um, 1e-12),
              what + ": overshoot " + num(r.overshoot_um * 1e3) + " nm");
        judge(300.0 / std::max(r.settle_ms, 1e-9), what + ": settles in " + num(r.settle_ms) + " ms");
        // the fall-back is our law's criterion: the paper's law (gate_jumps off) rings on the
        // 100 nm step by design (Paper2Steps.ThePapersLawRingsOnX)
        if (size < 1.0 && c.gate_jumps)
          judge(0.005 / std::max(r.dip_um, 1e-12), what + ": falls back " + num(r.dip_um * 1e3) + " nm");
      }
    {
      const auto circle5 = [&](Ctrl ctrl) {
        return contour(run_xy<double>(
                           d, ctrl, AxisRef{AxisRef::sine, {5000.0, 0.5e-3, 0.0, 0.0}, {}, 0, 0, 0},
                           AxisRef{AxisRef::sine, {5000.0, 0.5e-3, 1.5707963267948966, 0.0}, {}, 0, 0, 0},
                           4000.0),
                       2000.0, 4000.0, 5000.0)
            .radial_um;
      };
      const double cm = circle5(Ctrl::cm_nctf), conv = circle5(Ctrl::nctf);
      judge(conv / std::max(cm, 1e-12) / 50.0,
            "5 mm circle: CM " + num(cm) + " um, conventional / CM " + num(conv / std::max(cm, 1e-12)));
    }
    const XYTrace b =
        run_xy<double>(d, Ctrl::cm_nctf, AxisRef{AxisRef::sine, {1.0, 0.5e-3, 0.0, 0.0}, {}, 0, 0, 0},
                       AxisRef{AxisRef::sine, {1.0, 0.5e-3, 1.5707963267948966, 0.0}, {}, 0, 0, 0}, 4000.0);
    const double radial = contour(b, 2000.0, 4000.0, 1.0).radial_um;
    const bool steps_ok = worst_margin >= 1.0;
    const double circle_margin = 0.25 / std::max(radial, 1e-12);
    char msg[256];
    std::snprintf(msg, sizeof msg, "margin %.2f (%s), circle B %.2f (radial %.1f nm) at KP = K_Pu / %.2f",
                  worst_margin, worst_what.c_str(), circle_margin, radial * 1e3, d.margin);
    if (steps_ok && circle_margin >= 1.0) {
      d.steps.push_back(
          {"check", ptp::Status::ok, std::min(1.0, std::min(worst_margin, circle_margin) - 0.0), msg});
      return d;
    }
    if (!steps_ok && attempt < 2) {
      d.steps.push_back({"check", ptp::Status::warn_convergence_bound, 0.0,
                         std::string(msg) + ": lowering the gain (margin x 1.5) and redoing III"});
      if (const ptp::Status g = gains(d.margin * 1.5); ptp::is_error(g))
        return fail("III", g, "eq. 3 / eq. 5 with the lowered gain");
      continue;
    }
    return fail(
        "check", ptp::Status::inconsistent,
        std::string(msg) +
            (steps_ok ? ": the contour is outside 25 % of circle B: redo step I (the NCT) on the machine"
             : worst_what.find("falls back") != std::string::npos
                 ? ": the 100 nm step still falls back with the gain lowered twice: a fall-back of one count "
                   "of the table sensor (plant.laser.resolution) is quantisation, not gain: a finer sensor"
                 : ": the steps still fail with the gain lowered twice: redo step II on the machine"));
  }
}

inline Design run_design(Friction fr, const DesignChoices& c = {}) {
  return run_design(Machine::paper(fr), c);
}

/// A ready-made CM-NCTF parameter set in controller units (a Coulomb-like curved NCT with a
/// 50 1/s chord, ptp_paper2's PI gains and notch), for the soak and the robustness tests.
template <std::size_t M>
ptp::NctfControllerParams<M> example_nctf_params(double spacing_um) {
  ptp::NctfControllerParams<M> p;
  p.nct.spacing = spacing_um;
  p.nct.alpha = 0.05;
  for (std::size_t i = 1; i < M; ++i) {
    const double d = spacing_um * static_cast<double>(i);
    p.nct.rate[i] = std::min(0.05 * d, std::sqrt(0.3 * d));
  }
  p.pi = {.kp = 4.616, .ki_per_s = 3.278e3, .output_limit = kCurrentLimit, .sample_rate_hz = 1000.0 / kT};
  p.notch = {.freq_hz = 259.2,
             .zeta = 1.0,
             .sample_rate_hz = 1000.0 / kT,
             .d_micro = 0.211,
             .hysteresis = 0.5,
             .require_rest = true,
             .rest_rate = 1e-6,
             .fade_samples = 16,
             .dwell_samples = 100};
  p.use_notch = true;
  return p;
}

// The paper's inputs (Tables 3, 6 and Figs. 16-17); circles: X sine, Y cosine.
struct Input {
  std::string name;
  double amplitude_um, freq_hz;  // triangle: freq = 1 / period
  bool square;
  double paper_cm_um, paper_other_um;  // CM and (conventional or PI-D) radial / overshoot, paper
};
inline AxisRef circle_axis(double a, double f_hz, bool cosine) {
  AxisRef r;
  r.kind = AxisRef::sine;
  r.s = ptp::Sine{a, f_hz * 1e-3, cosine ? 1.5707963267948966 : 0.0, 0.0};
  return r;
}
inline AxisRef square_axis(double a, double period_s, bool second) {
  AxisRef r;
  r.kind = AxisRef::triangle;
  r.tri = ptp::Triangle{a, period_s * 1e3, second ? 0.25 : 0.5, 0.0};  // X starts at +A, Y at 0: the diamond
  return r;
}

}  // namespace paper2
