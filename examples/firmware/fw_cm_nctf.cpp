// Firmware example 3: a Continuous Motion NCTF loop with the conditional notch (paper 2) in
// Q15.16 fixed point on every core, closed around the simulated X ball-screw axis (LuGre
// friction, whose update uses ptp::sim::det_exp: host and target runs are bit-comparable).
// Design step I runs on the target: the NCT is built from the free deceleration of an open-loop
// run (recorded every 10th sample: RAM is 16 KiB). The gains and the notch are ptp_paper2's
// design (docs/paper2.md).
#include <ptp/design/nctf_design.hpp>
#include <ptp/nctf_controller.hpp>
#include <ptp/placement.hpp>
#include <ptp/reference.hpp>
#include <ptp/sim/ball_screw.hpp>

#include <array>
#include <cmath>
#include <cstdint>

#include "platform.hpp"

namespace {

using T = ptp::fixed<std::int32_t, 16>;  // um, ms, A
constexpr double kT = 0.2;               // ms
constexpr std::size_t kNct = 64, kRec = 160, kDecim = 10;
double um(double m) { return m * 1e6; }

ptp::sim::BallScrew g_axis;
ptp::NctfController<T, kNct, ptp::nctf::ContinuousMotion> g_ctl;
std::array<double, kRec> g_x{}, g_v{};

ptp::Status design(ptp::NctfControllerParams<kNct>& p) {
  // I: 2 A for 150 ms, then the drive cut, on the Y axis (as ptp_paper2); every 10th sample kept
  ptp::sim::BallScrew ol;
  fw::require(ol.set_params(ptp::sim::BallScrewParams::y_axis()), "open-loop plant");
  std::size_t n = 0, cut = 0;
  double prev = um(ol.motor_position_measured());
  for (std::size_t k = 0; k < 8000 && n < kRec; ++k) {
    (void)ol.step(k < 750 ? 2.0 : 0.0);
    const double enc = um(ol.motor_position_measured());
    const double v = (enc - prev) / kT;
    prev = enc;
    if (k == 750) cut = n;
    if (k % kDecim == 0) {
      g_x[n] = um(ol.laser());
      g_v[n] = v;
      ++n;
    }
  }
  std::size_t first = 0;
  const std::size_t nd = ptp::design::free_deceleration(g_v.data(), n, cut, first);
  const double span = std::fabs(g_x[first + nd - 1] - g_x[first]);
  const ptp::Status s = ptp::design::build_nct<kNct>(g_x.data() + first, g_v.data() + first, nd,
                                                     span / (kNct - 1) * 1.02, 0.05, p.nct);
  p.pi = {.kp = 4.616,
          .ki_per_s = 3.278 * 1e3,
          .output_limit = 6.0,
          .sample_rate_hz = 1000.0 / kT};  // ptp_paper2: zeta 2, K_Pu / 4
  p.notch = {.freq_hz = 259.2,
             .zeta = 1.0,
             .sample_rate_hz = 1000.0 / kT,
             .d_micro = 0.211,
             .hysteresis = 0.5,
             .require_rest = true,
             .rest_rate = 1e-6,
             .fade_samples = 16,
             .dwell_samples = 100};  // step IV
  p.use_notch = true;
  return s;
}

/// The control step, placed in RAM on the target (PTP_HOT, examples/firmware/CMakeLists.txt
/// defines PTP_HOT_SECTION for this example; ctest firmware.ramfunc.<core> checks the address).
PTP_HOT T control_step(T xr, T rate, T x, T v) { return g_ctl.step(xr, rate, x, v); }

/// Run a reference for n samples; print the worst |e| after `from` samples, in picometres.
template <class Ref>
void run(const char* name, Ref ref, std::size_t n, std::size_t from) {
  auto p = ptp::sim::BallScrewParams::x_axis();
  p.current_limit = 6.0;
  fw::require(g_axis.set_params(p), "X axis plant");
  g_ctl.reset();
  double prev_enc = um(g_axis.motor_position_measured()), prev_ref = ref(0);
  double worst = 0, overshoot = 0;
  std::int32_t active = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double xr = ref(k);
    const double enc = um(g_axis.motor_position_measured());
    const T u =
        control_step(ptp::from_double<T>(xr), ptp::from_double<T>((xr - prev_ref) / kT),
                     ptp::from_double<T>(um(g_axis.laser())), ptp::from_double<T>((enc - prev_enc) / kT));
    prev_enc = enc;
    prev_ref = xr;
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
  const ptp::Status s = design(p);
  fw::metric("nct.status", static_cast<std::int64_t>(s));
  if (ptp::is_error(s) || ptp::is_error(g_ctl.set_params(p))) return 1;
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
