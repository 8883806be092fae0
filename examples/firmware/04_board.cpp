// SPDX-License-Identifier: MIT
// Firmware example 4: interrupt-driven CM-NCTF on an STM32F405 (QEMU netduinoplus2), the way it
// runs on a machine.
//
// - The control step runs in TIM2's update interrupt at 5 kHz; main() only designs, plans,
//   retunes and reports. Text goes out over USART1 (QEMU -serial), not semihosting.
// - The interrupt talks to the hardware through a small board interface (board/board.hpp):
//   16-bit counter registers of the table's laser and the motor encoder, which it extends
//   (ptp::EncoderCounter) into absolute positions in counts, and the current as an integer (uA).
//   board::VirtualAxis (the simulated X ball-screw axis, advanced after each sample) here, or
//   board::Stm32Axis (encoder timer, DAC) in fw_board_real, built with -DPTP_BOARD_REAL.
// - The axis works far from the count's origin: 1 mm below the int32 wrap of the laser's count
//   (2^31 counts of 1.24 nm, 2.66 m), and its 2 mm move wraps the 16-bit registers 25 times.
//   The references are generated in the interrupt (ptp::PeriodicGenerator, ptp::PathGenerator:
//   integer counts), the error and the rates are formed in integers (LookaheadQueue,
//   PositionRate): no double in the interrupt, which ctest firmware.no_double.fw_board.<core>
//   proves from the disassembly. float on the M4F, Q15.16 on the M0+ (fw::Scalar).
// - Sensor faults: step_guarded with a SensorGuard on each sensor, and an installed error hook
//   that puts the axis into its safe state (no current, latched) in the sample in which the fault
//   is seen.
// - Retuning while it runs: the main loop designs new PI gains (double math, set_params on a
//   staging loop) as fast as it can and publishes the whole loop's coefficients (the NCT table,
//   the PI, the notch, the rate scale) through a ptp::Mailbox; the interrupt takes the newest
//   at the next sample boundary, checks the writer's checksum and adopts it (PositionLoop::adopt:
//   every block at once, the PI bumpless). Every adopted set must be complete.
//
// Phases: 0.2 s holding position while retuning, 0.3 s of a 1 um triangle while retuning, 20 ms
// at rest, a 2 mm jerk-limited move (140 ms) and 100 ms to settle, then the table sensor fails
// (its signal is lost) and the axis must be safe in that same sample.
#include <ptp/axis/encoder_counter.hpp>
#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/periodic_generator.hpp>
#include <ptp/axis/position_rate.hpp>
#include <ptp/axis/reference.hpp>
#include <ptp/core/status.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/sensor_guard.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/runtime/mailbox.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>

#include "board/board.hpp"
#include "board/stm32f4_board.hpp"
#include "board/stm32f4_regs.hpp"
#include "support/platform.hpp"
#include "support/x_axis_design.hpp"
#if defined(PTP_BOARD_REAL)
#include "board/stm32f4_axis.hpp"
#else
#include "board/virtual_axis.hpp"
#endif

namespace {

using T = fw::Scalar;  // um, ms, A
constexpr std::size_t kNct = 64;
constexpr double kT = fw::kT_ms;
constexpr double kLaserUm = 1.24e-3, kMotorUm = 2000.0 / 1048576.0;  // um per count
constexpr std::uint32_t kRest = 1000, kRetuneEnd = 2500, kMoveAt = 2600, kMoveEnd = 3300;
constexpr std::uint32_t kFaultAt = 3800, kSamples = 4000;
// TIM2's period in (QEMU's virtual) microseconds: the 5 kHz loop's 200, except on an FPU-less core,
// where the virtual axis's plant (a two-mass model in soft-float double, advanced in PendSV after
// each sample) needs about 0.3 ms of emulated time by itself: there the timer ticks every 1 ms
// and the plant still advances 0.2 ms per sample. The control interrupt itself takes at most about
// 8500 instructions on the M0+ (isr_max_ns), in the samples that take a whole retuned set of the
// loop (about 2900 when only the PI was retuned): on a 48 MHz part, retune at a lower rate.
#if defined(__ARM_ARCH_6M__)
constexpr std::uint32_t kTimerUs = 1000;
#else
constexpr std::uint32_t kTimerUs = 200;
#endif
// the laser's count at the table's zero: 1 mm below 2^31; the motor encoder's at the same place
constexpr std::int64_t kLaserOrigin = (std::int64_t{1} << 31) - 806452;
constexpr std::int64_t kMotorOrigin = 1000000000;

using Nctf = ptp::NctfController<T, kNct, ptp::nctf::ContinuousMotion>;
using Queue = ptp::LookaheadQueue<T, 2, 0, ptp::Units::scaled>;  // um from the laser's counts
using Loop = ptp::PositionLoop<T, Queue, Nctf>;

#if defined(PTP_BOARD_REAL)
board::Stm32Axis g_axis;
#else
board::VirtualAxis g_axis{kT * 1000.0};
#endif
Loop g_loop;
Queue g_queue;
ptp::PositionRate<T> g_velocity;  // um/ms from the motor encoder's counts
ptp::EncoderCounter<std::uint16_t> g_table, g_motor;
ptp::SensorGuard g_table_guard, g_motor_guard;
// the references, planned in main() and stepped in the interrupt
ptp::PeriodicGenerator g_triangle;
ptp::PathGenerator<9> g_move;
const ptp::Triangle kTriangle{1.0, 300.0, 0.75, 0.0};  // um, ms: 0 at its start, back at 0 after 1500 samples
// 2 mm at up to 25 mm/s, 0.5 m/s^2 and 50 m/s^3 (um, ms), 20 ms after the triangle: 140 ms
const ptp::LimitedMove kMove{(kMoveAt - kRetuneEnd) * kT, 2000.0, 25.0, 0.5, 0.05};

// One published set of the whole loop's coefficients, with the writer's serial number and checksum.
struct GainSet {
  Loop::Coefficients loop;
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
// FNV-1a over the set's 32-bit words and its serial: a word at a time, so that checking a set in
// the interrupt costs a few hundred instructions
std::uint32_t checksum_of(const GainSet& g) noexcept {
  static_assert(sizeof(g.loop) % 4 == 0, "whole words");
  std::uint32_t h = 2166136261u;
  const auto* bytes = reinterpret_cast<const unsigned char*>(&g.loop);
  for (std::size_t i = 0; i < sizeof(g.loop); i += 4) {
    std::uint32_t w = 0;
    std::memcpy(&w, bytes + i, 4);
    h = (h ^ w) * 16777619u;
  }
  return (h ^ g.serial) * 16777619u;
}

// What the interrupt records for main() (volatile: written in the interrupt).
constexpr std::uint32_t kNone = 0xFFFFFFFFu;
volatile std::uint32_t g_sample = 0, g_adopted = 0, g_torn = 0, g_last_serial = 0;
volatile std::uint32_t g_safe_sample = kNone, g_nonzero_after_safe = 0, g_wraps16 = 0, g_int32_wraps = 0;
volatile bool g_safe = false;
volatile std::int32_t g_max_jump_rest_ua = 0, g_cmd_at_fault_ua = -1;
volatile std::int64_t g_max_err_track = 0, g_max_err_move = 0, g_err_settled = 0;  // Q32.32 counts
volatile std::uint32_t g_isr_max = 0;   // the longest interrupt, TIM5 ticks
volatile std::uint32_t g_overruns = 0;  // samples still running when the timer's next update came
#if defined(PTP_BOARD_SLOW_STEP)
// fw_board_slow: these samples take 1.5 timer periods (a step that overruns), its test counts them
constexpr std::uint32_t kSlowFrom = 1200, kSlowSamples = 10;
#endif
std::int32_t g_last_ua = 0;
std::int64_t g_last_turn = 0;
std::int32_t g_last_counts = 0;

// The error hook: any error a ptp block reports (here: a guard's sensor fault) makes the axis
// safe at once, inside the interrupt that found it.
void on_error(const ptp::ErrorInfo& /*e*/) noexcept {
  if (g_safe) return;
  g_safe = true;
  g_safe_sample = g_sample;
  g_axis.disable();
}

std::int64_t magnitude(ptp::Displacement d) noexcept { return d.raw() < 0 ? -d.raw() : d.raw(); }
/// The current in uA, for the drive (an integer, as a DAC takes it).
template <class S>
std::int32_t to_microamps(S u) noexcept {
  if constexpr (ptp::scalar_traits<S>::is_fixed)
    return static_cast<std::int32_t>((static_cast<std::int64_t>(u.raw()) * 1000000) >> 16);
  else
    return fw::rounded(u * 1e6f);
}

}  // namespace

// --- the control interrupt -------------------------------------------------------------------
extern "C" void TIM2_IRQHandler() {
  const std::uint32_t t0 = board::clock();
  stm32f4::TIM2.SR() = ~stm32f4::TIM_SR_UIF;
  const std::uint32_t k = g_sample;
  if (k >= kSamples) return;
  GainSet set;
  bool adopted = false;
  if (g_gains.take(set)) {  // a sample boundary: adopt the newest complete set
    if (checksum_of(set) != set.checksum || !set.loop.valid()) {
      g_torn = g_torn + 1;
    } else if (ptp::is_ok(g_loop.adopt(set.loop))) {
      adopted = true;
      g_adopted = g_adopted + 1;
      g_last_serial = set.serial;
    }
  }
  // the hardware's counters, extended; the reference, generated; both absolute, in counts
  const board::Counters c = g_axis.read_counters();
  const ptp::Position x = g_table.update(c.table), motor = g_motor.update(c.motor);
  const std::int64_t turn = g_table.count() >> 16;  // the register's turns: a change is one wrap
  if (turn != g_last_turn) g_wraps16 = g_wraps16 + 1;
  g_last_turn = turn;
  if ((x.counts() < 0) != (g_last_counts < 0)) g_int32_wraps = g_int32_wraps + 1;  // far from 0: a wrap
  g_last_counts = x.counts();
  ptp::Position xr;
  if (k < kRest)
    xr = ptp::Position::from_counts(kLaserOrigin);
  else if (k < kRetuneEnd)
    xr = g_triangle.step();
  else
    xr = g_move.step();
  (void)g_queue.push(xr);
  T u{};
  if (!g_safe) {
    ptp::Status st = ptp::Status::ok;
    if (ptp::is_error(g_motor_guard.check(motor))) {  // a fault calls on_error before it returns
      u = g_loop.fault_step(T{});
    } else {
      u = g_loop.step_guarded(g_queue, x, g_table_guard, &st, T{}, g_velocity.step(motor), c.table_valid);
    }
  }
  const std::int32_t ua = to_microamps(u);
  g_axis.write_command(ua);
  if (k == kFaultAt) g_cmd_at_fault_ua = ua;
  if (g_safe && ua != 0) g_nonzero_after_safe = g_nonzero_after_safe + 1;
  if (adopted && k < kRest && k > 100) {  // at rest: does a gain change move the command?
    const std::int32_t jump = ua > g_last_ua ? ua - g_last_ua : g_last_ua - ua;
    if (jump > g_max_jump_rest_ua) g_max_jump_rest_ua = jump;
  }
  // the tracking error as the controller sees it, x_r - x, exactly in counts
  const std::int64_t err = magnitude(xr - x);
  if (k > kRest + 50 && k < kRetuneEnd && err > g_max_err_track) g_max_err_track = err;
  if (k >= kMoveAt && k < kMoveEnd && err > g_max_err_move) g_max_err_move = err;
  if (k == kFaultAt - 1) g_err_settled = err;
  g_last_ua = ua;
  g_sample = k + 1;
#if defined(PTP_BOARD_SLOW_STEP)
  if (k >= kSlowFrom && k < kSlowFrom + kSlowSamples)
    while (board::clock() - t0 < kTimerUs * 1500u) {
    }
#endif
  const std::uint32_t took = board::clock() - t0;  // QEMU: virtual ns = instructions
  if (took > g_isr_max) g_isr_max = took;
  // an overrun: the timer's next update is pending already (its flag was cleared at the top).
  // The interrupt then runs again at once, late; two or more periods count once.
  if ((stm32f4::TIM2.SR() & stm32f4::TIM_SR_UIF) != 0u) g_overruns = g_overruns + 1;
}

namespace {
/// Q32.32 counts of the laser as whole nm.
std::int64_t nm(std::int64_t counts_q32) {
  return static_cast<std::int64_t>(static_cast<double>(counts_q32) * 0x1p-32 * kLaserUm * 1e3 + 0.5);
}
}  // namespace

int main() {
  board::usart_init();
  fw::write("fw_board: CM-NCTF in TIM2's interrupt at 5 kHz, STM32F405, retuned from main()\n");
  ptp::NctfControllerParams<kNct> p;
  fw::require(fw::design_x_axis(p), "design");
  fw::require(g_loop.get<Nctf>().set_params(p), "controller");
  fw::require(g_loop.set_params({.rate_scale = 1.0 / kT}), "the loop's rate scale");
  fw::require(g_queue.set_params({.units_per_count = kLaserUm}), "the laser's counts");
  fw::require(g_velocity.set_params({.rate_per_count = kMotorUm / kT}), "the motor encoder's counts");
  // plausible: 50 um per sample (250 mm/s), the table within +-10 mm of its zero
  fw::require(
      g_table_guard.set_params({.max_jump_counts = 50.0 / kLaserUm,
                                .travel_min_counts = static_cast<double>(kLaserOrigin) - 1e4 / kLaserUm,
                                .travel_span_counts = 2e4 / kLaserUm}),
      "table sensor guard");
  fw::require(g_motor_guard.set_params({.max_jump_counts = 50.0 / kMotorUm}), "motor encoder guard");
  const ptp::Position origin = ptp::Position::from_counts(kLaserOrigin);
  const ptp::SamplingParams laser_counts{.counts_per_unit = 1.0 / kLaserUm, .period = kT};
  fw::require(g_triangle.plan(kTriangle, origin, laser_counts), "the triangle's generator");
  fw::require(g_move.plan(kMove, origin, laser_counts), "the move's generator");
#if defined(PTP_BOARD_REAL)
  g_axis.configure();
#else
  fw::require(g_axis.configure(), "virtual axis");
  g_axis.set_origin(kLaserOrigin, kMotorOrigin);
  g_axis.inject_sensor_fault_at(kFaultAt);
#endif
  const board::Counters c0 = g_axis.read_counters();  // homed: the registers read at the origin
  g_table.reset(c0.table, kLaserOrigin);
  g_motor.reset(c0.motor, kMotorOrigin);
  g_last_turn = g_table.count() >> 16;
  g_last_counts = g_table.position().counts();
  g_queue.prime(origin);
  (void)g_velocity.step(g_motor.position());
  ptp::set_error_hook(on_error);
  board::control_timer_start(kTimerUs);  // 5 kHz: one sample of 0.2 ms per interrupt

  // Retune as fast as the main loop can: every set is designed in double (set_params on a
  // staging loop's PI), filled into the mailbox's free slot field by field and published. The
  // interrupt preempts this loop at arbitrary points of it.
  Loop staging;
  fw::require(staging.get<Nctf>().set_params(p), "the staging controller");
  fw::require(staging.set_params({.rate_scale = 1.0 / kT}), "the staging loop's rate scale");
  std::uint32_t serial = 0;
  while (g_sample < kRetuneEnd) {
    const double f = 0.8 + 0.04 * static_cast<double>(serial % 11u);  // 0.8 ... 1.2 of the design
    const ptp::Status s = staging.get<Nctf>().pi().set_params({.kp = p.pi.kp * f,
                                                               .ki_per_s = p.pi.ki_per_s * (2.0 - f),
                                                               .output_limit = 6.0,
                                                               .sample_rate_hz = 5000.0});
    if (ptp::is_error(s)) break;
    GainSet& slot = g_gains.stage();
    slot.loop = staging.coefficients();
    std::atomic_signal_fence(std::memory_order_seq_cst);  // the stores in this order (torn control)
    slot.serial = serial;
    slot.checksum = checksum_of(slot);
    g_gains.publish();
    ++serial;
  }
  // the last set published: the design's own, for the move
  (void)staging.get<Nctf>().pi().set_params(p.pi);
  GainSet& slot = g_gains.stage();
  slot.loop = staging.coefficients();
  slot.serial = serial;
  slot.checksum = checksum_of(slot);
  g_gains.publish();
  ++serial;
  while (g_sample < kSamples) {
  }
  board::control_timer_stop();
  ptp::set_error_hook(nullptr);

  fw::metric("samples", g_sample);
  fw::metric("published", serial);
  fw::metric("adopted", g_adopted);
  fw::metric("torn", g_torn);
  fw::metric("last_adopted_serial_behind", static_cast<std::int64_t>(serial - 1u - g_last_serial));
  fw::metric("max_jump_at_rest_uA", g_max_jump_rest_ua);
  fw::metric("max_err_nm", nm(g_max_err_track));
  fw::metric("move_max_err_nm", nm(g_max_err_move));
  fw::metric("settled_err_nm", nm(g_err_settled));
  fw::metric("wraps16", g_wraps16);
  fw::metric("int32_wraps", g_int32_wraps);
  fw::metric("fault_sample", kFaultAt);
  fw::metric("safe_sample", g_safe_sample);
  fw::metric("cmd_at_fault_uA", g_cmd_at_fault_ua);
  fw::metric("nonzero_after_safe", g_nonzero_after_safe);
  fw::metric("isr_max_ns", g_isr_max);
  fw::metric("overruns", g_overruns);
  return 0;
}
