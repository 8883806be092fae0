// SPDX-License-Identifier: MIT
// A real STM32F4 axis at register level (RM0090), as fw_board_real builds it (not run here):
//   position: an incremental encoder on TIM3 in encoder mode 3 (PA6/PA7, AF2), 16-bit counter
//             extended to 32 bits in software (read at least once per half a counter turn);
//   command:  DAC channel 1 on PA4 into a current amplifier, +-amps_full_scale over 0..4095;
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
  static constexpr double um_per_count = 0.5;     // encoder resolution (paper 2: 0.5 um)
  static constexpr float amps_full_scale = 6.0f;  // the amplifier's current at DAC code 4095 / 0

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
    last_cnt_ = static_cast<std::uint16_t>(TIM3.CNT());
  }
  [[nodiscard]] Positions read_positions() noexcept {
    const auto cnt = static_cast<std::uint16_t>(stm32f4::TIM3.CNT());
    count_ += static_cast<std::int16_t>(static_cast<std::uint16_t>(cnt - last_cnt_));  // wrap-safe
    last_cnt_ = cnt;
    const double x = static_cast<double>(count_) * um_per_count;
    return {x, x};
  }
  void write_command(float amps) noexcept {
    const float a = disabled_ ? 0.0f : amps;
    const float code = 2048.0f + a / amps_full_scale * 2047.0f;
    stm32f4::reg(stm32f4::DAC_DHR12R1) = code <= 0.0f      ? 0u
                                         : code >= 4095.0f ? 4095u
                                                           : static_cast<std::uint32_t>(code + 0.5f);
  }
  void disable() noexcept {
    disabled_ = true;
    stm32f4::reg(stm32f4::DAC_DHR12R1) = 2048u;  // 0 A (a real drive also drops its enable line)
  }
  [[nodiscard]] std::uint32_t now_us() const noexcept { return stm32f4::TIM5.CNT(); }

 private:
  std::int32_t count_{0};
  std::uint16_t last_cnt_{0};
  bool disabled_{false};
};
static_assert(Board<Stm32Axis>);

}  // namespace board
