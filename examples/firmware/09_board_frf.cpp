// SPDX-License-Identifier: MIT
// Firmware example 9: identifying the machine on the board (STM32F405, QEMU netduinoplus2). The
// loop is closed and an Excitation block's PRBS is added to its command in TIM2's interrupt, its
// slow motion to the reference (integer counts), so that friction slides instead of sticking; the
// interrupt logs the excitation, the command the drive received and the position in the slow
// motion's frame (x - x_r, counts) through a LogRing, and the main loop sends them over USART1 as
// ptp::log frames, one table per experiment:
//   table 1: paper 1's linear stage, P loop, 1 kHz, 20 s, 40 mm/s (DAC codes, 0.5 um counts)
//   table 2: paper 2's X ball screw, PD loop (the D on the motor encoder), 5 kHz, 4 s (uA, 1.24 nm)
//   table 3: the same with the nut 10x softer (an 80 Hz mode)
//   table 4: the same with the table 5x heavier (gains x5)
// On the host: `ptp_tune decode --table N` -> `ptp_tune frf` (the FRF with its coherence) ->
// `ptp_tune ilc` (table 1: the design that fw_board_ilc_designed runs) and `ptp_tune nct --frf`
// (tables 2-4: the notch). ctest firmware.board_frf.m4f runs the whole chain.
#include <ptp/axis/encoder_counter.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/excitation.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/runtime/log_frame.hpp>
#include <ptp/runtime/log_ring.hpp>

#include <array>
#include <atomic>
#include <cstdint>

#include "board/stm32f4_board.hpp"
#include "board/stm32f4_regs.hpp"
#include "board/virtual_axis.hpp"
#include "support/platform.hpp"

namespace {

using Record = std::array<float, 3>;  // excitation, command, position (x - x_r)
using Queue = ptp::LookaheadQueue<float, 1, 0>;
using Loop = ptp::PositionLoop<float, Queue, ptp::PControl<float>>;

// The stage: P at 200 1/s in DAC codes per count (as fw_board_ilc), a PRBS of 0.01 m/s and a slow
// motion of 40 mm/s: fast enough that the PRBS never reverses the stage into its friction's stick
// (at 10 mm/s a third of the points lose their coherence, and the rest are 1.7 dB off).
constexpr double kStageCount = board::VirtualStage::count_m, kStageUnit = board::VirtualStage::command_unit,
                 kStageSpeed = 0.04;
constexpr std::uint32_t kStageSamples = 20000;
// The screw: PD at 13000 A/m and 300 A s/m (times the table's mass), a PRBS of 0.2 A, 2 mm/s.
constexpr double kScrewT = 2e-4, kLaser = board::VirtualAxis::laser_count_m,
                 kMotor = board::VirtualAxis::motor_count_m, kScrewSpeed = 0.002;
constexpr std::uint32_t kScrewSamples = 20000;
// the counters' values at the plants' zero: the motions cross the int32 wrap of the extended
// counts, and the 16-bit registers wrap (the screw's laser about 100 times per experiment)
constexpr std::int64_t kStageOrigin = (std::int64_t{1} << 31) - 400000;
constexpr std::int64_t kLaserOrigin = (std::int64_t{1} << 31) - 3000000, kMotorOrigin = -5000;

board::VirtualStage g_stage{1000.0};
board::VirtualAxis g_axis{kScrewT * 1e6};
ptp::EncoderCounter<std::uint16_t> g_table, g_motor;
ptp::CountScale<float, ptp::Units::counts> g_counts;  // a Displacement -> float counts
Queue g_queue;
Loop g_loop;
ptp::Excitation<float, ptp::excite::Prbs> g_ex;
ptp::LogRing<Record, 256> g_log;

enum Phase : std::uint32_t { kIdle, kStage, kScrew };
std::atomic<std::uint32_t> g_phase{kIdle};  // set by main (release), back to idle by the interrupt
// the interrupt's while not idle
std::uint32_t g_k = 0, g_samples = 0;
ptp::Position g_ref{}, g_motor_prev{};
float g_ff = 0.0f, g_kd = 0.0f, g_motion_motor = 0.0f;  // speed feedforward; D gain; motor counts/sample

float counts(ptp::Displacement d) noexcept {
  bool sat = false;
  return g_counts.to_units(d, sat);
}

}  // namespace

extern "C" void TIM2_IRQHandler() {
  stm32f4::TIM2.SR() = ~stm32f4::TIM_SR_UIF;
  const std::uint32_t phase = g_phase.load(std::memory_order_acquire);
  if (phase == kIdle) return;
  const board::Counters c = phase == kStage ? g_stage.read_counters() : g_axis.read_counters();
  const ptp::Position x = g_table.update(c.table);
  (void)g_queue.push(g_ref);
  const float excitation = g_ex.step();
  float u = g_loop.step(g_queue, x) + (g_ex.done() ? 0.0f : g_ff) + excitation;
  if (phase == kScrew) {  // the D term on the motor's speed in the slow motion's frame
    const ptp::Position m = g_motor.update(c.motor);
    u -= g_kd * (counts(m - g_motor_prev) - (g_ex.done() ? 0.0f : g_motion_motor));
    g_motor_prev = m;
  }
  const std::int32_t command = fw::rounded(u);
  (void)g_log.push({excitation, static_cast<float>(command), counts(x - g_ref)});  // full: dropped, counted
  if (phase == kStage)
    g_stage.write_command(command);  // DAC codes
  else
    g_axis.write_command(command);  // uA
  g_ref = g_ref + g_ex.motion();
  g_k = g_k + 1;
  if (g_k == g_samples) g_phase.store(kIdle, std::memory_order_release);
}

namespace {

std::array<std::uint8_t, ptp::log::max_frame_size(64)> g_frame{};
std::uint16_t g_seq = 0;
constexpr const char* kColumns = "excitation,command,position";

void send_header(std::uint8_t table) noexcept {
  board::usart_send(g_frame.data(),
                    ptp::log::encode_header(g_seq++, table, kColumns, g_frame.data(), g_frame.size()));
}

/// One experiment in the interrupt, its records sent as `table` while it runs.
void run(std::uint8_t table, Phase phase, std::uint32_t samples, std::uint32_t period_us) noexcept {
  send_header(table);
  g_k = 0;
  g_samples = samples;
  g_phase.store(phase, std::memory_order_release);
  board::control_timer_start(period_us);
  Record r{};
  for (std::uint32_t sent = 0;;) {
    const bool done = g_phase.load(std::memory_order_acquire) == kIdle;  // before the pop (fw_board_log)
    if (g_log.pop(r)) {
      board::usart_send(g_frame.data(),
                        ptp::log::encode_record<3>(g_seq++, table, r, g_frame.data(), g_frame.size()));
      if (++sent % 1000 == 0) send_header(table);  // again: a lost header is not fatal
    } else if (done) {
      break;
    }
  }
  board::control_timer_stop();
}

/// The excitation and the P gain (command units per count) for an experiment; thread level, at rest.
void excite(double amplitude, double rate_hz, double motion_counts_per_s, double kp) noexcept {
  fw::require(g_ex.set_params({.amplitude = amplitude,
                               .sample_rate_hz = rate_hz,
                               .prbs_order = 17,  // a period longer than the record
                               .repeats = 0,
                               .motion_counts_per_s = motion_counts_per_s}),
              "excitation");
  g_ex.reset();
  fw::require(g_loop.block<0>().set_params({.kp = kp}), "P");
  g_loop.reset();
}

}  // namespace

int main() {
  board::usart_init();
  // --- table 1: the stage, 1 kHz ---
  fw::require(g_stage.configure(), "virtual stage");
  g_stage.set_origin(kStageOrigin);
  g_table.reset(g_stage.read_counters().table, kStageOrigin);  // homed
  g_ref = g_table.position();
  g_queue.prime(g_ref);
  excite(0.01 / kStageUnit, 1000.0, kStageSpeed / kStageCount, 200.0 * kStageCount / kStageUnit);
  g_ff = static_cast<float>(kStageSpeed / kStageUnit);
  run(1, kStage, kStageSamples, 1000);

  // --- tables 2-4: the ball screw, 5 kHz: nominal, a softer nut, a heavier table ---
  struct Variant {
    double stiffness, mass;
  };
  constexpr std::array<Variant, 3> kVariants{{{1.0, 1.0}, {0.1, 1.0}, {1.0, 5.0}}};
  for (std::size_t v = 0; v < kVariants.size(); ++v) {
    auto p = ptp::sim::BallScrewParams::x_axis();
    p.stiffness *= kVariants[v].stiffness;
    p.table_mass *= kVariants[v].mass;
    fw::require(g_axis.configure(p), "virtual ball screw");
    g_axis.set_origin(kLaserOrigin, kMotorOrigin);
    const board::Counters c = g_axis.read_counters();
    g_table.reset(c.table, kLaserOrigin);
    g_motor.reset(c.motor, kMotorOrigin);
    g_motor_prev = g_motor.position();
    g_ref = g_table.position();
    g_queue.prime(g_ref);
    excite(0.2e6, 1.0 / kScrewT, kScrewSpeed / kLaser, 13000.0 * kVariants[v].mass * kLaser * 1e6);
    g_ff = 0.0f;  // the D term is on the speed error: no feedforward
    g_kd = static_cast<float>(300.0 * kVariants[v].mass * kMotor / kScrewT * 1e6);  // uA per count/sample
    g_motion_motor = static_cast<float>(kScrewSpeed * kScrewT / kMotor);
    run(static_cast<std::uint8_t>(2 + v), kScrew, kScrewSamples, static_cast<std::uint32_t>(kScrewT * 1e6));
  }
  // end with a system reset, not fw::exit: its "exit" text would trail the binary stream
  stm32f4::reg(stm32f4::SCB_AIRCR) = stm32f4::AIRCR_SYSRESETREQ;
  for (;;) {
  }
}
