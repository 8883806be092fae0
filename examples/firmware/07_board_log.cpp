// SPDX-License-Identifier: MIT
// Firmware example 7 ("firmware 1" of the closed tuning loop, docs/tuning.md): the board runs
// paper 2's design experiments and logs them for the tuning tools (STM32F405, QEMU
// netduinoplus2). Every experiment runs in TIM2's interrupt at 5 kHz on the virtual axis; the
// main loop sets each one up while the interrupt is idle and drains the log over USART1 as
// ptp::log frames (COBS, CRC-16, sequence numbers), each table after its own header frame.
//
// Table 1, step I: 2 A for 150 ms on the Y axis, then the drive cut (the free deceleration is the
//   NCT); one record per sample (t, current, table and motor position).
// Table 2, step II: the P-only gain sweep. The sweep needs an NCT, so the main loop builds one
//   from the records it has just sent (ptp::design, the same functions as `ptp_tune nct`; design
//   math is fine in main). Four runs, as the host demo: X and Y, each in the macro range (a 20 um
//   step) and the micro-dynamic range (0.1 um). Per run the gain doubles from 1 until the loop
//   oscillates (the current swings over more than u_s / 2 in the last 100 ms of a 1 s
//   experiment), then 5 bisections in the last bracket; one record per experiment.
//
// On the host: `ptp_tune decode --table 1` -> `ptp_tune nct`, `--table 2` -> `ptp_tune pi`; the
// headers they write build firmware 2 (fw_board_tuned). ctest firmware.board_log.m4f runs it.
#include <ptp/design/nctf_design.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/runtime/log_frame.hpp>
#include <ptp/runtime/log_ring.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "board/stm32f4_board.hpp"
#include "board/stm32f4_regs.hpp"
#include "board/virtual_axis.hpp"
#include "support/platform.hpp"

namespace {

constexpr double kT = 0.2;                                      // ms (5 kHz)
constexpr std::uint32_t kSamples = 2500, kCut = 750;            // step I: 0.5 s, the drive cut at 150 ms
constexpr std::uint32_t kRunSamples = 5000, kWatchFrom = 4500;  // step II: 1 s, the last 100 ms watched
constexpr float kUs = 6.0f;                                     // A, the current limit u_s
constexpr std::size_t kNct = 256;                               // as ptp_tune nct
using Record = std::array<float, 4>;  // table 1: t_s, current_A, position_um, motor_um

board::VirtualAxis g_axis{kT * 1000.0};
ptp::LogRing<Record, 256> g_log;
ptp::NctfController<float, kNct> g_ctl;  // step II: P-only, the NCT from step I

// What the interrupt does: set by main (release) when the interrupt's objects are ready, and
// back to idle by the interrupt (release) when it is done with them.
enum Phase : std::uint32_t { kStepI, kIdle, kRunning };
std::atomic<std::uint32_t> g_phase{kStepI};
std::uint32_t g_k = 0;  // the sample within the phase (the interrupt's while not idle)
struct Run {
  float step_um;
  double prev_motor_um;
  float lo, hi;  // the current in the watched window
} g_run{};

void wait_for_interrupt() noexcept { __asm volatile("wfi"); }  // QEMU skips the idle time

}  // namespace

extern "C" void TIM2_IRQHandler() {
  stm32f4::TIM2.SR() = ~stm32f4::TIM_SR_UIF;
  const std::uint32_t phase = g_phase.load(std::memory_order_acquire);
  if (phase == kIdle) return;
  const std::uint32_t k = g_k;
  const double table_um = g_axis.table_um(), motor_um = g_axis.motor_um();  // the logged unit
  if (phase == kStepI) {
    const float amps = k < kCut ? 2.0f : 0.0f;
    (void)g_log.push({static_cast<float>(k) * 2e-4f, amps, static_cast<float>(table_um),
                      static_cast<float>(motor_um)});  // a full ring drops the record, counted
    g_axis.write_command(fw::rounded(amps * 1e6f));
  } else {  // one sample of a P-only experiment (the host demo's step II, the same loop)
    const double v = k == 0 ? 0.0 : (motor_um - g_run.prev_motor_um) / kT;
    g_run.prev_motor_um = motor_um;
    const float u = g_ctl.step(g_run.step_um - static_cast<float>(table_um), 0.0f, static_cast<float>(v));
    g_axis.write_command(fw::rounded(u * 1e6f));
    if (k >= kWatchFrom) {
      g_run.lo = u < g_run.lo ? u : g_run.lo;
      g_run.hi = u > g_run.hi ? u : g_run.hi;
    }
  }
  g_k = k + 1;
  if ((phase == kStepI && k + 1 == kSamples) || (phase == kRunning && k + 1 == kRunSamples))
    g_phase.store(kIdle, std::memory_order_release);
}

namespace {

std::array<std::uint8_t, ptp::log::max_frame_size(64)> g_frame{};
std::uint16_t g_seq = 0;
// the log's tables: every frame carries its table's number (ptp_tune decode --table N)
constexpr std::uint8_t kStepTable = 1, kSweepTable = 2;
constexpr const char* kStepColumns = "t_s,current_A,position_um,motor_um";
void send_header(std::uint8_t table, const char* columns) noexcept {
  board::usart_send(g_frame.data(),
                    ptp::log::encode_header(g_seq++, table, columns, g_frame.data(), g_frame.size()));
}
template <std::size_t N>
void send_record(std::uint8_t table, const std::array<float, N>& r) noexcept {
  board::usart_send(g_frame.data(),
                    ptp::log::encode_record<N>(g_seq++, table, r, g_frame.data(), g_frame.size()));
}

// Step I's records as sent (float), kept for the board's own NCT: 2 x 20 KB of RAM.
std::array<double, kSamples> g_pos{}, g_vel{};
ptp::NctfControllerParams<kNct> g_params{};

/// One P-only experiment in the interrupt; returns the current's peak-to-peak once settled.
float experiment(bool x_axis, float step_um, double kp) noexcept {
  fw::require(g_axis.configure(!x_axis), "axis");  // at rest at 0, as the host's fresh plant
  g_params.pi = {
      .kp = kp, .ki_per_s = 0.0, .output_limit = static_cast<double>(kUs), .sample_rate_hz = 1000.0 / kT};
  fw::require(g_ctl.set_params(g_params), "P-only controller");
  g_ctl.reset();
  g_run = {step_um, 0.0, 1e9f, -1e9f};
  g_k = 0;
  g_phase.store(kRunning, std::memory_order_release);
  while (g_phase.load(std::memory_order_acquire) == kRunning) wait_for_interrupt();
  return g_run.hi - g_run.lo;
}

}  // namespace

int main() {
  board::usart_init();
  fw::require(g_axis.configure(true), "Y axis");
  send_header(kStepTable, kStepColumns);
  board::control_timer_start(200);  // 5 kHz

  // --- step I: drain the interrupt's records over the USART, keep them for the NCT ---
  Record r{};
  std::uint32_t n = 0, sent = 0;
  for (;;) {
    // read "done" before trying the ring: a record pushed after a failed pop() but before the
    // check would otherwise be left behind
    const bool done = g_phase.load(std::memory_order_acquire) != kStepI;
    if (g_log.pop(r)) {
      send_record<4>(kStepTable, r);
      if (++sent % 1000 == 0) send_header(kStepTable, kStepColumns);  // again: a lost header is not fatal
      if (n < kSamples) {
        g_pos[n] = static_cast<double>(r[2]);
        g_vel[n] = static_cast<double>(r[3]);  // the motor position; its difference below
        ++n;
      }
    } else if (done) {
      break;
    }
  }
  for (std::uint32_t i = n; i-- > 1;) g_vel[i] = (g_vel[i] - g_vel[i - 1]) / kT;  // um/ms, as ptp_tune
  g_vel[0] = 0.0;
  std::size_t first = 0;
  const std::size_t nd = ptp::design::free_deceleration(g_vel.data(), n, kCut, first);
  const double span = nd > 1 ? std::fabs(g_pos[first + nd - 1] - g_pos[first]) : 0.0;
  fw::require(ptp::design::build_nct<kNct>(g_pos.data() + first, g_vel.data() + first, nd,
                                           span / (kNct - 1) * ptp::design::NctfProcedure::nct_span_margin,
                                           0.05, g_params.nct),
              "NCT from step I");

  // --- step II: the P-only sweep, four runs ---
  send_header(kSweepTable, "run,kp,current_pp_A");
  struct Sweep {
    bool x_axis;
    float step_um;
  };
  constexpr std::array<Sweep, 4> kRuns{{{true, 20.0f}, {true, 0.1f}, {false, 20.0f}, {false, 0.1f}}};
  for (std::size_t run = 0; run < kRuns.size(); ++run) {
    const auto tried = [&](double kp) {
      const float pp = experiment(kRuns[run].x_axis, kRuns[run].step_um, kp);
      send_record<3>(kSweepTable, {static_cast<float>(run), static_cast<float>(kp), pp});
      return pp > 0.5f * kUs;
    };
    double lo = 0.0, hi = 0.0;
    for (double kp = 1.0; kp <= 512.0; kp *= 2.0) {
      if (tried(kp)) {
        hi = kp;
        break;
      }
      lo = kp;
    }
    if (hi == 0.0 || lo == 0.0) continue;     // never or always oscillates: ptp_tune pi says so
    for (int i = 0; i < 5; ++i) {             // the bracket to 2^(1/32): K_Pu within 1.1 %
      const double mid = std::sqrt(lo * hi);  // geometric: gains span decades
      (tried(mid) ? hi : lo) = mid;
    }
  }
  board::control_timer_stop();
  // end with a system reset, not fw::exit: its "exit" text would trail the binary stream
  stm32f4::reg(stm32f4::SCB_AIRCR) = stm32f4::AIRCR_SYSRESETREQ;
  for (;;) {
  }
}
