// Firmware example 7: the board logs its own experiment for the tuning tools (STM32F405, QEMU
// netduinoplus2). Paper 2's step I runs in TIM2's interrupt at 5 kHz on the virtual Y axis:
// 2 A for 150 ms, then the drive cut (the free deceleration is the NCT). Every sample the
// interrupt pushes one record (t, current, table and motor position) into a ptp::LogRing; the
// main loop drains it over USART1 as ptp::log frames (COBS, CRC-16, sequence numbers), header
// first. On the host: `ptp_tune decode` turns the captured stream into the CSV that
// `ptp_tune nct` reads (ctest firmware.board_log.m4f runs that chain).
#include <ptp/log_frame.hpp>
#include <ptp/log_ring.hpp>

#include <array>
#include <cstdint>

#include "board/stm32f4_board.hpp"
#include "board/stm32f4_regs.hpp"
#include "board/virtual_axis.hpp"
#include "platform.hpp"

namespace {

constexpr std::uint32_t kSamples = 2500, kCut = 750;  // 0.5 s; the drive cut at 150 ms
using Record = std::array<float, 4>;                  // t_s, current_A, position_um, motor_um
board::VirtualAxis g_axis{200.0};
ptp::LogRing<Record, 256> g_log;
volatile std::uint32_t g_sample = 0;

void send(const std::uint8_t* p, std::size_t n) noexcept {
  using namespace stm32f4;
  for (std::size_t i = 0; i < n; ++i) {
    while ((reg(USART1_SR) & USART_SR_TXE) == 0u) {
    }
    reg(USART1_DR) = p[i];
  }
}

}  // namespace

extern "C" void TIM2_IRQHandler() {
  stm32f4::TIM2.SR() = ~stm32f4::TIM_SR_UIF;
  const std::uint32_t k = g_sample;
  if (k >= kSamples) return;
  const float amps = k < kCut ? 2.0f : 0.0f;
  const board::Positions pos = g_axis.read_positions();
  (void)g_log.push({static_cast<float>(k) * 2e-4f, amps, static_cast<float>(pos.table_um),
                    static_cast<float>(pos.motor_um)});  // a full ring drops the record, counted
  g_axis.write_command(amps);
  g_sample = k + 1;
}

int main() {
  board::usart_init();
  if (ptp::is_error(g_axis.configure(true))) return 1;
  std::array<std::uint8_t, ptp::log::max_frame_size(64)> frame{};
  std::uint16_t seq = 0;
  send(frame.data(),
       ptp::log::encode_header(seq++, "t_s,current_A,position_um,motor_um", frame.data(), frame.size()));
  board::control_timer_start(200);  // 5 kHz
  Record r{};
  for (;;) {
    // read "done" before trying the ring: a record pushed after a failed pop() but before the
    // check would otherwise be left behind
    const bool done = g_sample >= kSamples;
    if (g_log.pop(r)) {
      send(frame.data(), ptp::log::encode_record<4>(seq++, r, frame.data(), frame.size()));
    } else if (done) {
      break;
    }
  }
  board::control_timer_stop();
  // end with a system reset, not fw::exit: its "exit" text would trail the binary stream
  stm32f4::reg(stm32f4::SCB_AIRCR) = stm32f4::AIRCR_SYSRESETREQ;
  for (;;) {
  }
}
