// Paper 2 scenarios on the simulated XY ball-screw table (host code: ptp_paper2 and the tests).
//
// Controller units: position in um, time in ms, so rates are um/ms = mm/s and the current is
// in A. Q15.16 then holds +-32 mm with 1.5e-5 um (0.015 nm) resolution. The X and Y axes are
// stacked as an XY table, each on its own BallScrew model, both run by the SAME parameter set
// (paper 2). The conditional notch is used on X only (paper: Y is stiff enough).
#pragma once

#include <ptp/design/nctf_design.hpp>
#include <ptp/nctf_controller.hpp>
#include <ptp/pid_anti_windup.hpp>
#include <ptp/reference.hpp>
#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/metrics.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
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

inline ptp::sim::BallScrewParams axis_params(bool x_axis, Friction f, double current_limit = kCurrentLimit) {
  auto p = x_axis ? ptp::sim::BallScrewParams::x_axis() : ptp::sim::BallScrewParams::y_axis();
  if (f == Friction::coulomb) p.set_coulomb(p.friction.coulomb);
  p.current_limit = current_limit;
  return p;
}

// ---------------------------------------------------------------------------------------------
// The design procedure of Sec. 3.2, run on the simulated plant
struct Design {
  ptp::NctfControllerParams<kNct> params{};  // NCT + PI (+ notch for X)
  double K{0}, alpha_fit{0}, kpu{0};
  std::array<double, 2> kpu_x{}, kpu_y{};  // {20 um step, 0.1 um step}
  double notch_hz{0}, d_micro{0};
  ptp::Status status{ptp::Status::not_ready};
  // the PI-D baseline of the paper (Fig. 7), in um / ms / A
  ptp::PidAntiWindupParams pid{.kp = 0.297,
                               .ki_per_s = 15.83,
                               .kd = 1.47,
                               .output_limit = kCurrentLimit,
                               .sample_rate_hz = 1000.0 / kT};
};

struct DesignChoices {
  double chord_slope{0.05};  // m = alpha [1/ms] (50 1/s; docs/design_notes.md: 50-100 1/s)
  double zeta{2.0};          // eq. 3 damping (zeta 1 at margin 2 limit-cycles in the pre-sliding range)
  // KP = K_Pu / margin: with 2, CM's one-sample step impulse overshoots 100 nm steps by ~115 nm
  double margin{4.0};
  double step_current{2.0};        // A, open-loop step for the NCT (top speed > fastest reference rate)
  double step_ms{150.0};           // ms before the drive is cut
  double zeta_notch{1.0};          // docs/design_notes.md: ~1 with rest gating (paper: 3)
  std::uint16_t notch_dwell{100};  // samples (20 ms) the on-conditions must hold: not mid-transient
  double u_s{kCurrentLimit};       // A, controller output limit (and the plant's, see axis_params)
  bool nct_from_y{true};           // the paper's NCT came from ref. [29]'s mechanism: the Y axis
};

/// Velocity from the motor encoder by backward difference [um/ms].
struct EncoderVelocity {
  double prev{0};
  bool primed{false};
  double step(double enc_um) {
    const double v = primed ? (enc_um - prev) / kT : 0.0;
    prev = enc_um;
    primed = true;
    return v;
  }
};

inline Design run_design(Friction fr, const DesignChoices& c = {}) {
  Design d;
  // I: open-loop step, then the drive cut: free deceleration -> NCT; eq. 1 fit -> K
  ptp::sim::BallScrew ol;
  ptp_examples::require(ol.set_params(axis_params(!c.nct_from_y, fr)), "open-loop plant");
  std::vector<double> x, v;
  EncoderVelocity ev;
  const auto n_on = static_cast<std::size_t>(c.step_ms / kT);
  for (std::size_t k = 0; k < n_on + 10000; ++k) {
    (void)ol.step(k < n_on ? c.step_current : 0.0);
    x.push_back(um(ol.laser()));
    v.push_back(ev.step(um(ol.motor_position_measured())));
  }
  std::size_t first = 0;
  const std::size_t nd = ptp::design::free_deceleration(v.data(), v.size(), n_on, first);
  const double span = std::fabs(x[first + nd - 1] - x[first]);
  d.status = ptp::design::build_nct<kNct>(x.data() + first, v.data() + first, nd, span / (kNct - 1) * 1.02,
                                          c.chord_slope, d.params.nct);
  const auto fit = ptp::design::fit_first_order(v.data() + 1, n_on - 1, kT, c.step_current);
  d.K = fit.K;
  d.alpha_fit = fit.alpha;
  // II: ultimate proportional gain: P-only NCTF on the X axis; sustained oscillation = the
  // current swinging over more than a quarter of +-u_s in the last 100 ms. Run in the macro
  // range (a 20 um step) and in the micro-dynamic range (a 0.1 um step, where the screw rests on
  // the pre-sliding spring and the loop becomes unstable at a lower gain); K_Pu is the smaller.
  double step_um = 20.0;
  bool on_x = true;
  const auto oscillates = [&](double kp) {
    ptp::sim::BallScrew b;
    ptp_examples::require(b.set_params(axis_params(on_x, fr)), "axis plant");
    ptp::NctfController<double, kNct> ctl;
    ptp::NctfControllerParams<kNct> p;
    p.nct = d.params.nct;
    p.pi = {.kp = kp, .ki_per_s = 0.0, .output_limit = c.u_s, .sample_rate_hz = 1000.0 / kT};
    ptp_examples::configure(ctl, p);
    EncoderVelocity e;
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 5000; ++k) {
      const double u = ctl.step(step_um, 0.0, um(b.laser()), e.step(um(b.motor_position_measured())));
      (void)b.step(u);
      if (k >= 4500) {
        lo = std::min(lo, u);
        hi = std::max(hi, u);
      }
    }
    return hi - lo > 0.25 * 2 * c.u_s;
  };
  // one parameter set serves both axes: the smallest ultimate gain over axis and range counts
  for (bool axis : {true, false}) {
    on_x = axis;
    step_um = 20.0;
    const double macro = ptp::design::ultimate_gain(oscillates, 0.05, 200.0, 24);
    step_um = 0.1;
    const double micro = ptp::design::ultimate_gain(oscillates, 0.05, 200.0, 24);
    (axis ? d.kpu_x : d.kpu_y) = {macro, micro};
  }
  d.kpu = std::min({d.kpu_x[0], d.kpu_x[1], d.kpu_y[0], d.kpu_y[1]});
  // III: eq. 3 with alpha = m and the eq. 5 check
  const auto g = ptp::design::pi_gains_from_kpu(d.K, c.chord_slope, c.zeta, d.kpu, c.margin);
  d.params.pi = {.kp = g.kp,
                 .ki_per_s = g.ki * 1e3,
                 .output_limit = c.u_s,
                 .sample_rate_hz = 1000.0 / kT};  // gains per ms
  d.pid.output_limit = c.u_s;
  d.status = ptp::worst(d.status, g.status);
  // IV: notch frequency and micro-dynamic range from the X axis's open-loop step response. The
  // second difference of the laser position removes the accelerating trend and leaves the
  // nut's ringing; its amplitude back in position units (/ (2 - 2 cos wT)) sets d_micro.
  ptp::sim::BallScrew ox;
  ptp_examples::require(ox.set_params(axis_params(true, fr)), "X axis plant");
  std::vector<double> xs, acc;
  for (int k = 0; k < 400; ++k) {
    (void)ox.step(k >= 10 ? c.step_current : 0.0);
    xs.push_back(um(ox.laser()));
  }
  for (std::size_t k = 1; k + 1 < xs.size(); ++k) acc.push_back(xs[k + 1] - 2 * xs[k] + xs[k - 1]);
  const auto vib = ptp::design::vibration(acc.data() + 10, 300, 1000.0 / kT, 10);
  d.notch_hz = vib.freq_hz;
  const double wT = 6.283185307179586 * vib.freq_hz * kT * 1e-3;
  d.d_micro = 2.0 * vib.amplitude / (2.0 - 2.0 * std::cos(wT));  // twice the elastic ringing amplitude
  d.params.notch = {.freq_hz = d.notch_hz,
                    .zeta = c.zeta_notch,
                    .sample_rate_hz = 1000.0 / kT,
                    .d_micro = d.d_micro,
                    .hysteresis = 0.5,
                    .require_rest = true,
                    .rest_rate = 1e-6,
                    .fade_samples = 16,
                    .dwell_samples = c.notch_dwell};
  d.params.use_notch = ptp::is_ok(vib.status);
  d.status = ptp::worst(d.status, vib.status);
  return d;
}

// ---------------------------------------------------------------------------------------------
// One axis under one controller, any scalar type
template <class T>
class AxisController {
 public:
  AxisController(Ctrl c, const Design& d, bool notch) : c_(c) {
    auto p = d.params;
    p.use_notch = notch && d.params.use_notch;
    ptp_examples::configure(cm_, p);
    ptp_examples::configure(conv_, p);
    ptp_examples::configure(pid_, d.pid);
  }
  double step(double xr, double xr_rate, double x, double v) {
    const T a = ptp::from_double<T>(xr), ar = ptp::from_double<T>(xr_rate), b = ptp::from_double<T>(x),
            bv = ptp::from_double<T>(v);
    switch (c_) {
      case Ctrl::cm_nctf:
        return ptp::to_double(cm_.step(a, ar, b, bv));
      case Ctrl::nctf:
        return ptp::to_double(conv_.step(a, ar, b, bv));
      case Ctrl::pid:
        return ptp::to_double(pid_.step(a - b, bv));
    }
    return 0.0;
  }
  [[nodiscard]] bool notch_active() const {
    return c_ == Ctrl::cm_nctf ? cm_.notch().active() : conv_.notch().active();
  }

 private:
  Ctrl c_;
  ptp::NctfController<T, kNct, ptp::nctf::ContinuousMotion> cm_;
  ptp::NctfController<T, kNct, ptp::nctf::Conventional> conv_;
  ptp::PidAntiWindup<T> pid_;
};

struct XYTrace {
  std::vector<double> t, xr, yr, x, y, ux, uy;  // ms, um, A
  std::vector<double> vx;                       // the X controller's velocity input, um/ms
};

/// Reference of one axis: position at time t [ms].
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

/// Run the XY table for `duration` ms; the reference rate is the backward difference of the
/// reference, like the measured velocity (so a step gives the one-sample impulse of Fig. 14).
template <class T>
XYTrace run_xy(const Design& d, Ctrl c, const AxisRef& rx, const AxisRef& ry, double duration, Friction fr,
               double* notch_on_fraction = nullptr) {
  ptp::sim::BallScrew bx, by;
  ptp_examples::require(bx.set_params(axis_params(true, fr)), "X axis plant");
  ptp_examples::require(by.set_params(axis_params(false, fr)), "Y axis plant");
  bx.reset(rx.at(0.0) * 1e-6);
  by.reset(ry.at(0.0) * 1e-6);
  AxisController<T> cx(c, d, true), cy(c, d, false);
  EncoderVelocity ex, ey;
  (void)ex.step(um(bx.motor_position_measured()));
  (void)ey.step(um(by.motor_position_measured()));
  XYTrace tr;
  double px = rx.at(0.0), py = ry.at(0.0);
  std::size_t on = 0;
  const auto n = static_cast<std::size_t>(duration / kT);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * kT;
    const double xr = rx.at(t), yr = ry.at(t);
    const double vx = ex.step(um(bx.motor_position_measured()));
    const double ux = cx.step(xr, (xr - px) / kT, um(bx.laser()), vx);
    const double uy = cy.step(yr, (yr - py) / kT, um(by.laser()), ey.step(um(by.motor_position_measured())));
    px = xr;
    py = yr;
    on += cx.notch_active() ? 1u : 0u;
    tr.t.push_back(t);
    tr.xr.push_back(xr);
    tr.yr.push_back(yr);
    tr.x.push_back(um(bx.laser()));
    tr.y.push_back(um(by.laser()));
    tr.vx.push_back(vx);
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
  double dip_um{0};  // the largest fall back after first reaching 90 % of the step (0: smooth)
};
/// Step of `size` um on one axis (the other holds): overshoot and the time after the step until
/// the error stays within `band` (a fraction of the step).
template <class T>
StepResult run_step(const Design& d, Ctrl c, bool x_axis, double size, double duration, Friction fr,
                    double band, XYTrace* keep = nullptr) {
  AxisRef s{AxisRef::step, {}, {}, 0.0, size, 10.0}, h{AxisRef::hold, {}, {}, 0.0, 0.0, 0.0};
  const XYTrace tr = x_axis ? run_xy<T>(d, c, s, h, duration, fr) : run_xy<T>(d, c, h, s, duration, fr);
  const auto& pos = x_axis ? tr.x : tr.y;
  std::vector<double> after, e;
  for (std::size_t k = 0; k < pos.size(); ++k)
    if (tr.t[k] >= 10.0) {
      after.push_back(pos[k]);
      e.push_back(size - pos[k]);
    }
  StepResult r;
  r.overshoot_um = ptp::sim::overshoot(after, 0.0, size);
  r.settle_ms = ptp::sim::settle_time(e, kT, 0.0, band * std::fabs(size));
  double peak = 0;
  bool reached = false;
  for (double x : after) {
    reached = reached || x >= 0.9 * size;
    peak = std::max(peak, x);
    if (reached) r.dip_um = std::max(r.dip_um, peak - x);
  }
  if (keep != nullptr) *keep = tr;
  return r;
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
