// SPDX-License-Identifier: MIT
// A real STM32F4 axis at register level (RM0090), as fw_board_real builds it (not run here):
//   position: an incremental encoder on TIM3 in encoder mode 3 (PA6/PA7, AF2), its 16-bit counter
//             register as it is (the firmware's ptp::EncoderCounter extends it: read it at least
//             once per half a counter turn);
//   command:  DAC channel 1 on PA4 into a current amplifier, +-6 A over 0..4095 (in integers);
//   time:     TIM5, 32-bit, counting microseconds (84 MHz APB1 timer clock, prescaler 83).
// The table sensor of paper 2 (a laser interferometer) has no standard interface; this sketch
// reads the same encoder for both positions. Scale factors are the machine's: set them here.
#pragma once

#include <cstdint>

#include "board.hpp"
#include "stm32f4_regs.hpp"

namespace board {

class Stm32Axis {
 public:
  static constexpr std::int32_t microamps_full_scale =
      6000000;  // the amplifier's current at DAC code 4095 / 0

  void configure() noexcept {
    using namespace stm32f4;
    modify(RCC_AHB1ENR, 0u, 1u << 0);                             // GPIOA
    modify(RCC_APB1ENR, 0u, (1u << 1) | (1u << 3) | (1u << 29));  // TIM3, TIM5, DAC
    // PA6, PA7: AF2 (TIM3 CH1/CH2); PA4: analog (DAC OUT1)
    modify(GPIOA_MODER, (3u << 12) | (3u << 14) | (3u << 8), (2u << 12) | (2u << 14) | (3u << 8));
    modify(GPIOA_AFRL, (0xFu << 24) | (0xFu << 28), (2u << 24) | (2u << 28));
    // TIM3: encoder mode 3 (count on both edges of both inputs), CC1/CC2 mapped on TI1/TI2
    TIM3.ARR() = 0xFFFFu;
    TIM3.CCMR1() = (1u << 0) | (1u << 8);
    TIM3.CCER() = 0;
    TIM3.SMCR() = 3u;
    TIM3.CR1() = TIM_CR1_CEN;
    // TIM5: free-running microseconds
    TIM5.PSC() = 83u;
    TIM5.ARR() = 0xFFFFFFFFu;
    TIM5.EGR() = TIM_EGR_UG;  // load the prescaler
    TIM5.CR1() = TIM_CR1_CEN;
    // DAC channel 1 at mid-scale (0 A)
    reg(DAC_CR) = 1u;
    reg(DAC_DHR12R1) = 2048u;
  }
  /// The encoder's counter for both positions (the table sensor of paper 2 is not wired here).
  [[nodiscard]] Counters read_counters() const noexcept {
    const auto cnt = static_cast<std::uint16_t>(stm32f4::TIM3.CNT());
    return {cnt, cnt, true};
  }
  void write_command(std::int32_t microamps) noexcept {
    const std::int32_t ma = (disabled_ ? 0 : microamps) / 1000;  // mA: the product below fits 32 bits
    const std::int32_t code = 2048 + ma * 2047 / (microamps_full_scale / 1000);
    stm32f4::reg(stm32f4::DAC_DHR12R1) = code <= 0      ? 0u
                                         : code >= 4095 ? 4095u
                                                        : static_cast<std::uint32_t>(code);
  }
  void disable() noexcept {
    disabled_ = true;
    stm32f4::reg(stm32f4::DAC_DHR12R1) = 2048u;  // 0 A (a real drive also drops its enable line)
  }
  [[nodiscard]] std::uint32_t now_us() const noexcept { return stm32f4::TIM5.CNT(); }

 private:
  bool disabled_{false};
};
static_assert(Board<Stm32Axis>);

}  // namespace board
