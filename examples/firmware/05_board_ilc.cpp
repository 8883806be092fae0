// SPDX-License-Identifier: MIT
// Firmware example 5: learning on the board without stalling the interrupt (STM32F405, QEMU
// netduinoplus2). P + look-ahead ILC (paper 1) runs in TIM2's interrupt at 1 kHz on the
// simulated linear stage; the repetitive task is the base move (2 mm in 15 ms) in cycles of 160
// samples, each followed by 40 samples at rest. The ILC's between-cycle update (O(N) with the
// zero-phase band: on M4F ~22 000 instructions, more than one 5 kHz period) runs in the main loop
// (ptp::ilc::Background: a second v^ buffer) while the interrupt keeps stepping; the interrupt
// switches to the new v^ at the next cycle's begin_cycle(). After cycle 4 the main loop retunes
// the whole loop live (coefficients.hpp): it designs the P gain x1.25 in a staging loop and
// publishes the loop's set through a ptp::Mailbox; the interrupt adopts it at cycle 5's start
// (PositionLoop::adopt; the Background ILC's law stays with the main loop) and the ILC keeps its
// memory. fw_learn_run does the same retune in place, so the cycles still compare bit for bit.
//
// The axis as a machine has it: its encoder is a 16-bit counter register that the interrupt
// extends (ptp::EncoderCounter) into an absolute position in counts, and the axis works far
// from the count's origin: the move crosses a wrap of the 16-bit counter and the int32 wrap of
// the extended count (2^31 counts). The reference is generated in the interrupt
// (ptp::PathGenerator, integer counts), the error formed in integers, the command written as the
// drive's integer code: no double in the interrupt (ctest firmware.no_double.fw_board_ilc). The
// learning is the same as fw_learn_run's in-place one at the origin, bit for bit: the test
// compares the cycles' metrics with its host build. The Ilc is compiled for 192 samples and runs
// the 160-sample cycle set at run time (IlcParams::cycle_samples). The last cycle is logged on
// USART2 as ptp::log frames (xr in counts from the move's start, the learned signal v^ in command
// units, one record per sample) for `ptp_tune fir`, paper 1's FIR fit (docs/tuning.md).
//
// fw_board_ilc_designed is this firmware with the ILC that `ptp_tune ilc` designed from an FRF
// (fw_board_frf's measured one, or the model's) in <build>/tuned/ilc.hpp: 12 cycles, each one
// reported, and no retune (ctest firmware.board_frf.m4f compares the two designs' cycles).
#include <ptp/axis/encoder_counter.hpp>
#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/reference.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/runtime/log_frame.hpp>
#include <ptp/runtime/log_ring.hpp>
#include <ptp/runtime/mailbox.hpp>

#include <array>
#include <cstdint>
#include <initializer_list>

#include "board/stm32f4_board.hpp"
#include "board/stm32f4_regs.hpp"
#include "board/virtual_axis.hpp"
#include "support/loop_metrics.hpp"
#include "support/platform.hpp"
#if defined(PTP_BOARD_ILC_DESIGNED)
#include "tuned/ilc.hpp"
#endif

namespace {

using T = fw::Scalar;  // float on the M4F, Q15.16 on the M0+
constexpr double kCount = board::VirtualStage::count_m, kT = 1e-3,
                 kKp = 200.0 * kCount / board::VirtualStage::command_unit;
constexpr std::size_t kCycle = 160, kPre = 20, kRest = 40;
constexpr double kRetuneGain = 1.25;
struct IlcDesign {
  double k;
  std::uint32_t tau_samples;
  double band_hz;
  std::uint32_t window_samples;  // the learning window (0: the whole cycle)
};
#if defined(PTP_BOARD_ILC_DESIGNED)
constexpr std::uint32_t kCycles = 12, kRetuneCycle = 0;  // no retune: the design's loop throughout
constexpr IlcDesign kDesign{kIlcK, static_cast<std::uint32_t>(kIlcTauSamples), kIlcBandHz, kIlcWindowSamples};
constexpr unsigned kSections = kIlcSections;
static_assert(kIlcCycleSamples == kCycle, "tuned/ilc.hpp: designed for another cycle");
#else
constexpr std::uint32_t kCycles = 8;
constexpr std::uint32_t kRetuneCycle = 5;       // as fw_learn_run: P x1.25 from cycle 5 on
constexpr IlcDesign kDesign{kKp, 5, 150.0, 0};  // fw_learn_run's design
constexpr unsigned kSections = 1;
#endif
// the encoder's count at the stage's zero: 2000 counts below 2^31, so the 2 mm move (4000 counts)
// crosses the int32 wrap of the extended count and a wrap of the 16-bit register
constexpr std::int64_t kOrigin = (std::int64_t{1} << 31) - 2000;

using IlcQueue = ptp::LookaheadQueue<T, 1, 0>;
constexpr std::size_t kCapacity = 192;  // the longest cycle this image can run
using Learner = ptp::Ilc<T, kCapacity, kSections, ptp::ilc::Background>;
using IlcLoop = ptp::PositionLoop<T, IlcQueue, ptp::PControl<T>, Learner>;

board::VirtualStage g_stage{kT * 1e6};
ptp::EncoderCounter<std::uint16_t> g_encoder;
ptp::PathGenerator<3> g_move;  // planned in main(), stepped in the interrupt
IlcLoop g_loop;
IlcQueue g_queue;
IlcLoop g_staging;                             // main(): the retune is designed here
ptp::Mailbox<IlcLoop::Coefficients> g_retune;  // main() -> the interrupt, taken at a cycle's start
volatile std::uint32_t g_retuned_cycle = 0;    // the cycle that began with the retuned loop
fw::CountMetrics g_mm;
volatile std::uint32_t g_sample = 0, g_cycle = 0;  // g_cycle: cycles begun
volatile std::uint32_t g_overruns = 0;             // samples still running when the next update came
volatile std::uint32_t g_int32_wraps = 0;          // samples in which counts() changed sign by wrapping
volatile bool g_report = false;                    // a cycle's metrics wait for main()
fw::CountMetrics g_done;                           // those metrics (valid while g_report)
ptp::LogRing<std::array<float, 2>, 256> g_log;     // the last cycle: xr [counts], v^ [U]
std::int32_t g_last_counts = 0;

/// v^ for the log, as a float (the log's records are floats): exact for Q15.16 within 2^24 raw.
template <class S>
float to_float(S v) noexcept {
  if constexpr (ptp::scalar_traits<S>::is_fixed)
    return static_cast<float>(v.raw()) * (1.0f / 65536.0f);
  else
    return v;
}

}  // namespace

extern "C" void TIM2_IRQHandler() {
  stm32f4::TIM2.SR() = ~stm32f4::TIM_SR_UIF;
  const std::uint32_t k = g_sample % (kCycle + kRest);
  if (k == 0) {  // a cycle boundary: adopt the finished update (O(1)), the reference from its start
    if (g_cycle >= kCycles) return;
    g_loop.block<1>().begin_cycle();
    IlcLoop::Coefficients retuned;
    if (g_retune.take(retuned) && ptp::is_ok(g_loop.adopt(retuned))) g_retuned_cycle = g_cycle + 1;
    g_move.restart();
    g_queue.prime(g_move.final_position() - ptp::Displacement::from_counts(4000));
    g_mm = fw::CountMetrics{};
    g_mm.start = g_move.final_position() - ptp::Displacement::from_counts(4000);
    g_mm.target = g_move.final_position();
    g_mm.end_sample = static_cast<std::int32_t>(kPre + 15);
    g_mm.band = ptp::Displacement::from_counts(10).raw();  // 5 um
    g_cycle = g_cycle + 1;
  }
  const ptp::Position ref = g_move.step();  // past the cycle's move it holds the end
  (void)g_queue.push(ref);
  const ptp::Position x = g_encoder.update(g_stage.read_counters().table);
  if (x.counts() < 0 && g_last_counts >= 0) g_int32_wraps = g_int32_wraps + 1;
  g_last_counts = x.counts();
  if (k < kCycle) g_mm.sample(static_cast<std::int32_t>(k), ref, x);
  if (k == kCycle) {  // the cycle is recorded: hand its metrics to main()
    g_done = g_mm;
    g_report = true;
  }
  const T u = g_loop.step(g_queue, x);
  if (g_cycle == kCycles && k < kCycle)  // v^: the command less the P loop's share
    (void)g_log.push(
        {static_cast<float>(static_cast<std::int32_t>((ref - g_mm.start).raw() >> 16)) * (1.0f / 65536.0f),
         to_float(u - g_loop.block<0>().output())});
  g_stage.write_command(fw::rounded(u));                               // the drive's 16-bit DAC code
  if (k + 1 == kCycle + kRest) g_stage.return_after_this_sample(0.0);  // the next repetition
  g_sample = g_sample + 1;
  // an overrun: the timer's next update is pending already (its flag was cleared at the top)
  if ((stm32f4::TIM2.SR() & stm32f4::TIM_SR_UIF) != 0u) g_overruns = g_overruns + 1;
}

int main() {
  board::usart_init();
  fw::write("fw_board_ilc: P + ILC in TIM2's interrupt at 1 kHz, the update in main(), STM32F405\n");
  fw::require(g_stage.configure(), "virtual stage");
  g_stage.set_origin(kOrigin);
  g_encoder.reset(g_stage.read_counters().table, kOrigin);  // homed: the register read at the origin
  g_last_counts = g_encoder.position().counts();
  fw::require(g_move.plan(ptp::Poly5Move{kPre * kT, 0.002, 0.015}, ptp::Position::from_counts(kOrigin),
                          {.counts_per_unit = 1.0 / kCount, .period = kT}),
              "the move's generator");
  for (IlcLoop* l : {&g_loop, &g_staging}) {  // the live loop, and the staging copy for the retune
    fw::require(l->block<0>().set_params({.kp = kKp}), "P");
    fw::require(l->block<1>().set_params({.k = kDesign.k,
                                          .tau_samples = kDesign.tau_samples,
                                          .cycle_samples = kCycle,
                                          .cutoff_hz = kDesign.band_hz,
                                          .sample_rate_hz = 1000.0,
                                          .window_samples = kDesign.window_samples}),
                "ILC");
  }
  board::control_timer_start(1000);  // 1 kHz
  std::uint32_t updates = 0, skipped = 0, longest = 0, reported = 0;
  auto& ilc = g_loop.block<1>();
  while (g_cycle < kCycles || g_sample % (kCycle + kRest) != 0) {
    if (g_report) {  // a cycle finished: its metrics (copied by the interrupt), then learn from it
      const fw::CountMetrics mm = g_done;
      g_report = false;
      ++reported;
      const std::uint32_t t0 = board::clock();
      const ptp::Status s = ilc.update_in_background();  // the interrupt keeps running meanwhile
      const std::uint32_t took = board::clock() - t0;
      if (ptp::is_ok(s)) {
        ++updates;
        longest = took > longest ? took : longest;
      } else {
        ++skipped;
      }
      if (reported + 1 == kRetuneCycle) {  // before the next cycle begins: publish the retune
        fw::require(g_staging.block<0>().set_params({.kp = kKp * kRetuneGain}), "the retuned P");
        g_retune.stage() = g_staging.coefficients();
        g_retune.publish();
      }
#if defined(PTP_BOARD_ILC_DESIGNED)
      if (reported > 0) {  // every cycle
#else
      if (reported == 1 || reported == 4 || reported == kCycles) {
#endif
        char name[] = "ilc_cycle00";
        name[9] = static_cast<char>('0' + (reported < 10 ? reported : reported / 10));
        name[10] = reported < 10 ? '\0' : static_cast<char>('0' + reported % 10);
        mm.print(name, kCount);
      }
    }
  }
  board::control_timer_stop();
  // the last cycle's record for ptp_tune fir, on the log channel
  board::log_usart_init();
  std::array<std::uint8_t, ptp::log::max_frame_size(16)> frame{};
  std::uint16_t seq = 0;
  board::log_send(frame.data(), ptp::log::encode_header(seq++, 1, "xr,vhat", frame.data(), frame.size()));
  std::array<float, 2> rec{};
  std::uint32_t logged = 0;
  while (g_log.pop(rec)) {
    board::log_send(frame.data(), ptp::log::encode_record<2>(seq++, 1, rec, frame.data(), frame.size()));
    ++logged;
  }
  fw::metric("logged", logged);
  fw::metric("cycles", reported);
  fw::metric("retuned_at_cycle", g_retuned_cycle);
  fw::metric("updates", updates);
  fw::metric("skipped", skipped);
  fw::metric("int32_wraps", g_int32_wraps);  // the extended count crossed 2^31 in every cycle
  // virtual ns of the longest update, interrupts included (with -icount shift=0: instructions)
  fw::metric("update_ns", longest);
  fw::metric("overruns", g_overruns);
  return 0;
}
