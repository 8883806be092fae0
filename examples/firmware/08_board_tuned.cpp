// SPDX-License-Identifier: MIT
// Firmware example 8 ("firmware 2" of the closed tuning loop, docs/tuning.md): CM-NCTF built from
// the headers that `ptp_tune nct` and `ptp_tune pi` wrote from firmware 1's logs (fw_board_log),
// configured at compile time, contouring on the virtual XY table of the STM32F405 (QEMU
// netduinoplus2). Both axes run in TIM2's interrupt at 5 kHz with one parameter set, the notch on
// X only, as paper 2 and the host demo do. Two contours, each over two periods with the second
// one measured: the 5 mm circle at 0.5 Hz and circle B (1 um at 0.5 Hz). The figures go out over
// USART1 as text; ctest firmware.board_tuned.m4f compares them with the host demo's.
//
// The headers come from the build directory: tuned/nct.hpp and tuned/pi.hpp (the test writes
// them there; by hand: the commands in docs/tuning.md, then `cmake --build <fw build> --target
// fw_board_tuned`).
#if !__has_include("tuned/nct.hpp") || !__has_include("tuned/pi.hpp")
#error "fw_board_tuned needs tuned/nct.hpp and tuned/pi.hpp (ptp_tune) in its build directory: docs/tuning.md"
#endif
#include "tuned/nct.hpp"
#include "tuned/pi.hpp"

#include <ptp/axis/reference.hpp>
#include <ptp/core/compile_time.hpp>
#include <ptp/paper2/nctf_controller.hpp>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "board/stm32f4_board.hpp"
#include "board/stm32f4_regs.hpp"
#include "board/virtual_axis.hpp"
#include "support/platform.hpp"

namespace {

constexpr double kT = 0.2;                                          // ms (5 kHz)
constexpr std::size_t kM = std::tuple_size_v<decltype(kNct.rate)>;  // the header's grid points
using T = float;                                                    // the M4F's FPU: um, ms, A
using Ctl = ptp::NctfController<T, kM, ptp::nctf::ContinuousMotion>;

/// The tuned parameter set: the NCT and the notch from step I (ptp_tune nct), the PI gains from
/// the sweep (ptp_tune pi), the host demo's choices for the rest (u_s 6 A, notch zeta 1, rest
/// gating, 20 ms dwell: docs/paper2.md).
constexpr ptp::NctfControllerParams<kM> tuned(bool notch) {
  ptp::NctfControllerParams<kM> p;
  p.nct = kNct;
  p.pi = {.kp = kPiKp, .ki_per_s = kPiKi * 1e3, .output_limit = 6.0, .sample_rate_hz = 1000.0 / kT};
  p.notch = {.freq_hz = kNotchHz,
             .zeta = 1.0,
             .sample_rate_hz = 1000.0 / kT,
             .d_micro = kDMicroUm,
             .hysteresis = 0.5,
             .require_rest = true,
             .rest_rate = 1e-6,
             .fade_samples = 16,
             .dwell_samples = 100};
  p.use_notch = notch && kNotchHz > 0.0;
  return p;
}
// a rejected set is a compile error here (ptp/core/compile_time.hpp): no design math in the image
constinit Ctl g_x = ptp::make_configured<Ctl>(tuned(true));
constinit Ctl g_y = ptp::make_configured<Ctl>(tuned(false));

board::VirtualAxis g_ax{kT * 1000.0}, g_ay{kT * 1000.0};

// One contour: X sine, Y cosine (the host demo's circles), run by the interrupt.
struct Contour {
  double a_um{0}, f_per_ms{0};
  std::uint32_t samples{0}, measure_from{0};
  std::uint32_t k{0};
  double prev_xr{0}, prev_yr{0}, prev_mx{0}, prev_my{0};
  double max_ex{0}, max_ey{0}, max_radial{0};
} g_c;
std::atomic<bool> g_running{false};

double circle(double a, double f, double t, bool cosine) noexcept {
  return ptp::Sine{a, f, cosine ? 1.5707963267948966 : 0.0, 0.0}.at(t).x;
}

}  // namespace

extern "C" void TIM2_IRQHandler() {
  stm32f4::TIM2.SR() = ~stm32f4::TIM_SR_UIF;
  if (!g_running.load(std::memory_order_acquire)) return;
  Contour& c = g_c;
  const double t = static_cast<double>(c.k) * kT;
  const double xr = circle(c.a_um, c.f_per_ms, t, false), yr = circle(c.a_um, c.f_per_ms, t, true);
  // (this example logs and compares in um, as the host demo does; fw_board shows the counters)
  const double tx = g_ax.table_um(), ty = g_ay.table_um(), mx = g_ax.motor_um(), my = g_ay.motor_um();
  const double vx = (mx - c.prev_mx) / kT, vy = (my - c.prev_my) / kT;
  const T ux = g_x.step(static_cast<T>(xr - tx), static_cast<T>((xr - c.prev_xr) / kT), static_cast<T>(vx));
  const T uy = g_y.step(static_cast<T>(yr - ty), static_cast<T>((yr - c.prev_yr) / kT), static_cast<T>(vy));
  g_ax.write_command(fw::rounded(ux * 1e6f));
  g_ay.write_command(fw::rounded(uy * 1e6f));
  c.prev_xr = xr;
  c.prev_yr = yr;
  c.prev_mx = mx;
  c.prev_my = my;
  if (c.k >= c.measure_from) {  // e = x_r - x as the controller sees it; radial about the centre
    const double ex = std::fabs(xr - tx), ey = std::fabs(yr - ty);
    const double er = std::fabs(std::sqrt(tx * tx + ty * ty) - c.a_um);
    c.max_ex = ex > c.max_ex ? ex : c.max_ex;
    c.max_ey = ey > c.max_ey ? ey : c.max_ey;
    c.max_radial = er > c.max_radial ? er : c.max_radial;
  }
  if (++c.k == c.samples) g_running.store(false, std::memory_order_release);
}

namespace {

void contour(const char* name, double a_um, double f_hz) {
  fw::require(g_ax.configure(false), "X axis");
  fw::require(g_ay.configure(true), "Y axis");
  g_ax.reset_to(circle(a_um, f_hz * 1e-3, 0.0, false));  // on the circle, at rest
  g_ay.reset_to(circle(a_um, f_hz * 1e-3, 0.0, true));
  g_x.reset();
  g_y.reset();
  const auto period = static_cast<std::uint32_t>(1000.0 / f_hz / kT + 0.5);
  g_c = Contour{};
  g_c.a_um = a_um;
  g_c.f_per_ms = f_hz * 1e-3;
  g_c.samples = 2 * period;  // one period to settle, the second measured
  g_c.measure_from = period;
  g_c.prev_xr = circle(a_um, g_c.f_per_ms, 0.0, false);
  g_c.prev_yr = circle(a_um, g_c.f_per_ms, 0.0, true);
  g_c.prev_mx = g_ax.motor_um();
  g_c.prev_my = g_ay.motor_um();
  g_running.store(true, std::memory_order_release);
  while (g_running.load(std::memory_order_acquire)) __asm volatile("wfi");  // QEMU skips the idle time
  fw::write(name);
  fw::write("\n");
  fw::metric("radial_pm", static_cast<std::int64_t>(g_c.max_radial * 1e6 + 0.5));
  fw::metric("max_x_pm", static_cast<std::int64_t>(g_c.max_ex * 1e6 + 0.5));
  fw::metric("max_y_pm", static_cast<std::int64_t>(g_c.max_ey * 1e6 + 0.5));
}

}  // namespace

int main() {
  board::usart_init();
  fw::write("fw_board_tuned: CM-NCTF from the board's own logs (ptp_tune nct + pi), TIM2 at 5 kHz\n");
  fw::metric("kp_milli", static_cast<std::int64_t>(kPiKp * 1e3 + 0.5));
  fw::metric("ki_milli", static_cast<std::int64_t>(kPiKi * 1e3 + 0.5));
  board::control_timer_start(200);
  contour("circle_5mm_0.5Hz", 5000.0, 0.5);
  contour("B", 1.0, 0.5);
  board::control_timer_stop();
  fw::exit(0);
}
