// SPDX-License-Identifier: MIT
// Firmware example 4: interrupt-driven CM-NCTF on an STM32F405 (QEMU netduinoplus2), the way it
// runs on a machine.
//
// - The control step runs in TIM2's update interrupt at 5 kHz; main() only designs, retunes and
//   reports. Text goes out over USART1 (QEMU -serial), not semihosting.
// - The interrupt talks to the hardware through a small board interface (board/board.hpp):
//   board::VirtualAxis (the simulated X ball-screw axis, stepped inside the interrupt) here, or
//   board::Stm32Axis (encoder timer, DAC) in fw_board_real, built with -DPTP_BOARD_REAL.
// - Sensor faults: step_guarded with a SensorGuard, and an installed error hook that puts the axis
//   into its safe state (no current, latched) in the sample in which the fault is seen.
// - Retuning while it runs: the main loop designs new PI gains (double math, set_params on a
//   staging block) as fast as it can and publishes each set through a ptp::Mailbox; the
//   interrupt takes the newest at the next sample boundary, checks the writer's checksum and
//   adopts it bumplessly (PiFreeze::adopt). Every adopted set must be complete.
//
// Phases: 0.2 s holding position while retuning, 0.3 s of a 1 um triangle while retuning, then
// the table sensor fails (reads NaN) and the axis must be safe in that same sample.
#include <ptp/mailbox.hpp>
#include <ptp/nctf_controller.hpp>
#include <ptp/reference.hpp>
#include <ptp/sensor_guard.hpp>
#include <ptp/status.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "board/board.hpp"
#include "board/stm32f4_board.hpp"
#include "board/stm32f4_regs.hpp"
#include "platform.hpp"
#include "x_axis_design.hpp"
#if defined(PTP_BOARD_REAL)
#include "board/stm32f4_axis.hpp"
#else
#include "board/virtual_axis.hpp"
#endif

namespace {

using T = float;  // the M4F's FPU: A, um, ms
constexpr std::size_t kNct = 64;
constexpr double kT = fw::kT_ms;
constexpr std::uint32_t kRest = 1000, kRetuneEnd = 2500, kFaultAt = 2600, kSamples = 2800;
constexpr double kVmaxUmPerMs = 500.0;  // 0.5 m/s: beyond it a velocity reading is absurd

#if defined(PTP_BOARD_REAL)
board::Stm32Axis g_axis;
#else
board::VirtualAxis g_axis{kT * 1000.0};
#endif
ptp::NctfController<T, kNct, ptp::nctf::ContinuousMotion> g_ctl;
ptp::SensorGuard g_guard;
const ptp::Triangle g_tri{1.0, 300.0, 0.75, 0.0};  // um, ms: starts at its lowest point, 0 um

// One published gain set, with the writer's serial number and checksum.
struct GainSet {
  ptp::PiFreeze<T>::Coefficients pi;
  std::uint32_t serial;
  std::uint32_t checksum;
};
#if !defined(PTP_BOARD_TORN_CONTROL)
ptp::Mailbox<GainSet> g_gains;
#else
// Negative control (fw_board_torn): the same hand-over without the mailbox, one shared set that
// the main loop overwrites in place. The interrupt then sometimes copies a set that the main
// loop is halfway through writing, and the checksum must catch it (its test expects torn > 0).
struct SharedSet {
  GainSet set{};
  GainSet& stage() noexcept { return set; }
  void publish() noexcept { std::atomic_signal_fence(std::memory_order_seq_cst); }
  bool take(GainSet& out) noexcept {
    out = set;
    return true;
  }
} g_gains;
#endif
std::uint32_t checksum_of(const GainSet& g) noexcept {  // FNV-1a over the set and its serial
  std::array<unsigned char, sizeof(g.pi) + sizeof(g.serial)> bytes{};
  std::memcpy(bytes.data(), &g.pi, sizeof(g.pi));
  std::memcpy(bytes.data() + sizeof(g.pi), &g.serial, sizeof(g.serial));
  std::uint32_t h = 2166136261u;
  for (const unsigned char b : bytes) h = (h ^ b) * 16777619u;
  return h;
}

// What the interrupt records for main() (volatile: written in the interrupt).
constexpr std::uint32_t kNone = 0xFFFFFFFFu;
volatile std::uint32_t g_sample = 0, g_adopted = 0, g_torn = 0, g_last_serial = 0;
volatile std::uint32_t g_safe_sample = kNone, g_nonzero_after_safe = 0;
volatile bool g_safe = false;
volatile float g_max_jump_rest = 0.0f, g_max_err_um = 0.0f, g_cmd_at_fault = -1.0f;
double g_prev_motor = 0.0, g_prev_ref = 0.0;
float g_last_u = 0.0f;

double reference_um(std::uint32_t k) noexcept {
  return k < kRest ? 0.0 : g_tri.at(static_cast<double>(k - kRest) * kT).x;
}

// The error hook: any error a ptp block reports (here: the guard's sensor fault) makes the axis
// safe at once, inside the interrupt that found it.
void on_error(const ptp::ErrorInfo& /*e*/) noexcept {
  if (g_safe) return;
  g_safe = true;
  g_safe_sample = g_sample;
  g_axis.disable();
}

}  // namespace

// --- the control interrupt -------------------------------------------------------------------
extern "C" void TIM2_IRQHandler() {
  stm32f4::TIM2.SR() = ~stm32f4::TIM_SR_UIF;
  const std::uint32_t k = g_sample;
  if (k >= kSamples) return;
  GainSet set;
  bool adopted = false;
  if (g_gains.take(set)) {  // a sample boundary: adopt the newest complete set
    if (checksum_of(set) != set.checksum || !set.pi.valid()) {
      g_torn = g_torn + 1;
    } else if (ptp::is_ok(g_ctl.pi().adopt(set.pi))) {
      adopted = true;
      g_adopted = g_adopted + 1;
      g_last_serial = set.serial;
    }
  }
  const board::Positions pos = g_axis.read_positions();
  const double xr = reference_um(k);
  const double v = (pos.motor_um - g_prev_motor) / kT;
  g_prev_motor = pos.motor_um;
  float u = 0.0f;
  if (!g_safe) {
    ptp::Status st = ptp::Status::ok;
    u = g_ctl.step_guarded(static_cast<T>(xr), static_cast<T>((xr - g_prev_ref) / kT), pos.table_um, v,
                           g_guard, kVmaxUmPerMs, &st);  // a fault calls on_error before it returns
  }
  g_prev_ref = xr;
  g_axis.write_command(u);
  if (k == kFaultAt) g_cmd_at_fault = u;
  if (g_safe && u != 0.0f) g_nonzero_after_safe = g_nonzero_after_safe + 1;
  if (adopted && k < kRest && k > 100) {  // at rest: does a gain change move the command?
    const float jump = std::fabs(u - g_last_u);
    if (jump > g_max_jump_rest) g_max_jump_rest = jump;
  }
#if !defined(PTP_BOARD_REAL)
  if (k > kRest + 50 && k < kRetuneEnd) {
    const auto err = static_cast<float>(std::fabs(xr - g_axis.table_um()));
    if (err > g_max_err_um) g_max_err_um = err;
  }
#endif
  g_last_u = u;
  g_sample = k + 1;
}

int main() {
  board::usart_init();
  fw::write("fw_board: CM-NCTF in TIM2's interrupt at 5 kHz, STM32F405, retuned from main()\n");
  ptp::NctfControllerParams<kNct> p;
  fw::require(fw::design_x_axis(p), "design");
  fw::require(g_ctl.set_params(p), "controller");
  fw::require(g_guard.set_params({.max_jump = 50.0, .max_abs = 1e5, .rearm_samples = 3}), "sensor guard");
#if defined(PTP_BOARD_REAL)
  g_axis.configure();
#else
  fw::require(g_axis.configure(), "virtual axis");
  g_axis.inject_sensor_fault_at(kFaultAt);
#endif
  g_prev_motor = g_axis.read_positions().motor_um;
  ptp::set_error_hook(on_error);
  board::control_timer_start(200);  // 5 kHz

  // Retune as fast as the main loop can: every set is designed in double (set_params on a
  // staging block), filled into the mailbox's free slot field by field and published. The
  // interrupt preempts this loop at arbitrary points of it.
  ptp::PiFreeze<T> staging;
  std::uint32_t serial = 0;
  while (g_sample < kRetuneEnd) {
    const double f = 0.8 + 0.04 * static_cast<double>(serial % 11u);  // 0.8 ... 1.2 of the design
    const ptp::Status s = staging.set_params({.kp = p.pi.kp * f,
                                              .ki_per_s = p.pi.ki_per_s * (2.0 - f),
                                              .output_limit = 6.0,
                                              .sample_rate_hz = 5000.0});
    if (ptp::is_error(s)) break;
    GainSet& slot = g_gains.stage();
    slot.pi = staging.coefficients();
    std::atomic_signal_fence(std::memory_order_seq_cst);  // the stores in this order (torn control)
    slot.serial = serial;
    slot.checksum = checksum_of(slot);
    g_gains.publish();
    ++serial;
  }
  while (g_sample < kSamples) {
  }
  board::control_timer_stop();
  ptp::set_error_hook(nullptr);

  fw::metric("samples", g_sample);
  fw::metric("published", serial);
  fw::metric("adopted", g_adopted);
  fw::metric("torn", g_torn);
  fw::metric("last_adopted_serial_behind", static_cast<std::int64_t>(serial - 1u - g_last_serial));
  fw::metric("max_jump_at_rest_uA", static_cast<std::int64_t>(g_max_jump_rest * 1e6f + 0.5f));
  fw::metric("max_err_nm", static_cast<std::int64_t>(g_max_err_um * 1e3f + 0.5f));
  fw::metric("fault_sample", kFaultAt);
  fw::metric("safe_sample", g_safe_sample);
  fw::metric("cmd_at_fault_uA", static_cast<std::int64_t>(g_cmd_at_fault * 1e6f));
  fw::metric("nonzero_after_safe", g_nonzero_after_safe);
  return 0;
}
