// SPDX-License-Identifier: MIT
// Firmware example 3: a Continuous Motion NCTF loop with the conditional notch (paper 2) in
// Q15.16 fixed point on every core, closed around the simulated X ball-screw axis (LuGre
// friction, whose update uses ptp::sim::det_exp: host and target runs are bit-comparable).
// Design step I runs on the target (x_axis_design.hpp): the NCT is built from the free
// deceleration of an open-loop run. The gains and the notch are ptp_paper2's design. Positions
// are the sensors' counts (the laser's 1.24 nm, the motor encoder's lead / 2^20): the queue forms
// the error and the reference rate from them in integers, PositionRate the velocity.
#include <ptp/axis/position_rate.hpp>
#include <ptp/axis/reference.hpp>
#include <ptp/core/placement.hpp>
#include <ptp/design/nctf_design.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/sim/ball_screw.hpp>

#include <array>
#include <cmath>
#include <cstdint>

#include "support/platform.hpp"
#include "support/x_axis_design.hpp"

namespace {

using T = ptp::fixed<std::int32_t, 16>;  // um, ms, A
constexpr std::size_t kNct = 64;
constexpr double kT = fw::kT_ms;
using fw::um;

constexpr double kLaserUm = 1.24e-3, kMotorUm = 2000.0 / 1048576.0;  // um per count

ptp::sim::BallScrew g_axis;
ptp::NctfController<T, kNct, ptp::nctf::ContinuousMotion> g_ctl;
ptp::LookaheadQueue<T, 2, 0, ptp::Units::scaled> g_queue;
ptp::PositionRate<T> g_velocity;

ptp::Position laser_counts(double um_) { return ptp::Position::from_double(std::nearbyint(um_ / kLaserUm)); }
ptp::Position motor_counts(double um_) { return ptp::Position::from_double(std::nearbyint(um_ / kMotorUm)); }

/// The control step, placed in RAM on the target (PTP_HOT, examples/firmware/CMakeLists.txt
/// defines PTP_HOT_SECTION for this example; ctest firmware.ramfunc.<core> checks the address).
PTP_HOT T control_step(ptp::Position xr, ptp::Position x, ptp::Position motor) {
  (void)g_queue.push(xr);
  bool saturated = false;
  const T e = g_queue.error(x, saturated);
  return g_ctl.step(e, g_queue.increment(0) * ptp::from_double<T>(1.0 / kT), g_velocity.step(motor));
}

/// Run a reference for n samples; print the worst |e| after `from` samples, in picometres.
template <class Ref>
void run(const char* name, Ref ref, std::size_t n, std::size_t from) {
  auto p = ptp::sim::BallScrewParams::x_axis();
  p.current_limit = 6.0;
  fw::require(g_axis.set_params(p), "X axis plant");
  g_ctl.reset();
  g_queue.prime(ptp::Position::from_double(ref(0) / kLaserUm));
  g_velocity.reset();
  (void)g_velocity.step(motor_counts(um(g_axis.motor_position_measured())));
  double worst = 0, overshoot = 0;
  std::int32_t active = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double xr = ref(k);
    const T u = control_step(ptp::Position::from_double(xr / kLaserUm), laser_counts(um(g_axis.laser())),
                             motor_counts(um(g_axis.motor_position_measured())));
    const double e = xr - um(g_axis.laser());
    if (k >= from) worst = std::fabs(e) > worst ? std::fabs(e) : worst;
    overshoot = -e > overshoot ? -e : overshoot;
    active += g_ctl.notch().active() ? 1 : 0;
    (void)g_axis.step(ptp::to_double(u));
  }
  char a[40], b[40], c[40];
  const auto cat = [](char* out, const char* x, const char* y) {
    int i = 0;
    for (; *x; ++x) out[i++] = *x;
    for (; *y; ++y) out[i++] = *y;
    out[i] = '\0';
    return out;
  };
  fw::metric(cat(a, name, ".max_err_pm"), static_cast<std::int64_t>(worst * 1e6 + 0.5));
  fw::metric(cat(b, name, ".overshoot_pm"), static_cast<std::int64_t>(overshoot * 1e6 + 0.5));
  fw::metric(cat(c, name, ".notch_samples"), active);
}

}  // namespace

int main() {
  ptp::NctfControllerParams<kNct> p;
  const ptp::Status s = fw::design_x_axis(p);
  fw::metric("nct.status", static_cast<std::int64_t>(s));
  if (ptp::is_error(s) || ptp::is_error(g_ctl.set_params(p))) return 1;
  fw::require(g_queue.set_params({.units_per_count = kLaserUm}), "the laser's counts");
  fw::require(g_velocity.set_params({.rate_per_count = kMotorUm / kT}), "the motor encoder's counts");
  fw::metric("nct.top_speed_um_per_s", static_cast<std::int64_t>(p.nct.rate[kNct - 1] * 1000.0 + 0.5));
  fw::write("fw_cm_nctf: CM-NCTF + conditional notch, Q15.16, simulated X ball-screw axis\n");
  // a 100 nm step at 10 ms; error after 100 ms (settled)
  run(
      "step100nm", [](std::size_t k) { return k >= 50 ? 0.1 : 0.0; }, 1500, 550);
  // square D on one axis: 1 um triangle, period 1.801 s, second half measured
  const ptp::Triangle tri{1.0, 1801.0, 0.5, 0.0};
  run(
      "triangle1um", [&](std::size_t k) { return tri.at(static_cast<double>(k) * kT).x; }, 18010, 9005);
  return 0;
}
