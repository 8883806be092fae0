// SPDX-License-Identifier: MIT
// The few STM32F4 registers the board example uses, from the STM32F405/415 reference manual
// (RM0090): no vendor SDK. Addresses are the real chip's; QEMU's netduinoplus2 models USART1,
// TIM2..5, the NVIC and the SCB, and ignores writes to the others (RCC, GPIO, DAC, TIM3 here).
#pragma once

#include <cstdint>

namespace stm32f4 {

/// The register at `address`: reg(USART1_DR) = c.
inline volatile std::uint32_t& reg(std::uint32_t address) noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}
/// Read-modify-write: clear `clear`, then set `set` (C++20 deprecates |= on volatile).
inline void modify(std::uint32_t address, std::uint32_t clear, std::uint32_t set) noexcept {
  reg(address) = (reg(address) & ~clear) | set;
}

// RCC (RM0090 7.3): clock enables
inline constexpr std::uint32_t RCC = 0x40023800u;
inline constexpr std::uint32_t RCC_AHB1ENR = RCC + 0x30u;  // bit 0 GPIOA
inline constexpr std::uint32_t RCC_APB1ENR = RCC + 0x40u;  // bit 0 TIM2, 1 TIM3, 3 TIM5, 29 DAC
inline constexpr std::uint32_t RCC_APB2ENR = RCC + 0x44u;  // bit 4 USART1

// GPIOA (RM0090 8.4)
inline constexpr std::uint32_t GPIOA = 0x40020000u;
inline constexpr std::uint32_t GPIOA_MODER = GPIOA + 0x00u;  // 2 bits per pin: 10 AF, 11 analog
inline constexpr std::uint32_t GPIOA_AFRL = GPIOA + 0x20u;   // pins 0..7, 4 bits each
inline constexpr std::uint32_t GPIOA_AFRH = GPIOA + 0x24u;   // pins 8..15

// General-purpose timers TIM2..TIM5 (RM0090 18.4): the same layout
struct Timer {
  std::uint32_t base;
  [[nodiscard]] volatile std::uint32_t& CR1() const noexcept { return reg(base + 0x00u); }
  [[nodiscard]] volatile std::uint32_t& SMCR() const noexcept { return reg(base + 0x08u); }
  [[nodiscard]] volatile std::uint32_t& DIER() const noexcept { return reg(base + 0x0Cu); }
  [[nodiscard]] volatile std::uint32_t& SR() const noexcept { return reg(base + 0x10u); }
  [[nodiscard]] volatile std::uint32_t& EGR() const noexcept { return reg(base + 0x14u); }
  [[nodiscard]] volatile std::uint32_t& CCMR1() const noexcept { return reg(base + 0x18u); }
  [[nodiscard]] volatile std::uint32_t& CCER() const noexcept { return reg(base + 0x20u); }
  [[nodiscard]] volatile std::uint32_t& CNT() const noexcept { return reg(base + 0x24u); }
  [[nodiscard]] volatile std::uint32_t& PSC() const noexcept { return reg(base + 0x28u); }
  [[nodiscard]] volatile std::uint32_t& ARR() const noexcept { return reg(base + 0x2Cu); }
};
inline constexpr Timer TIM2{0x40000000u}, TIM3{0x40000400u}, TIM5{0x40000C00u};
inline constexpr std::uint32_t TIM_CR1_CEN = 1u, TIM_DIER_UIE = 1u, TIM_SR_UIF = 1u, TIM_EGR_UG = 1u;
inline constexpr std::uint32_t TIM2_IRQn = 28u;

// DAC (RM0090 14.5): channel 1 on PA4, 12-bit right-aligned
inline constexpr std::uint32_t DAC = 0x40007400u;
inline constexpr std::uint32_t DAC_CR = DAC + 0x00u;  // bit 0 EN1
inline constexpr std::uint32_t DAC_DHR12R1 = DAC + 0x08u;

// USART1 (RM0090 30.6): PA9 TX, PA10 RX, AF7; QEMU's -serial
inline constexpr std::uint32_t USART1 = 0x40011000u;
inline constexpr std::uint32_t USART1_SR = USART1 + 0x00u;  // bit 7 TXE
inline constexpr std::uint32_t USART1_DR = USART1 + 0x04u;
inline constexpr std::uint32_t USART1_BRR = USART1 + 0x08u;
inline constexpr std::uint32_t USART1_CR1 = USART1 + 0x0Cu;  // 13 UE, 3 TE, 2 RE
inline constexpr std::uint32_t USART_SR_TXE = 1u << 7;
// USART2 (APB1, RCC_APB1ENR bit 17): PA2 TX, PA3 RX, AF7; QEMU's second -serial
inline constexpr std::uint32_t USART2 = 0x40004400u;
inline constexpr std::uint32_t USART2_SR = USART2 + 0x00u;
inline constexpr std::uint32_t USART2_DR = USART2 + 0x04u;
inline constexpr std::uint32_t USART2_BRR = USART2 + 0x08u;
inline constexpr std::uint32_t USART2_CR1 = USART2 + 0x0Cu;

// Cortex-M4 core (ARMv7-M ARM B3.4): NVIC enable and priority, SCB reset
inline constexpr std::uint32_t NVIC_ISER0 = 0xE000E100u;
inline constexpr std::uint32_t SCB_AIRCR = 0xE000ED0Cu;
inline constexpr std::uint32_t SCB_ICSR = 0xE000ED04u;
inline constexpr std::uint32_t ICSR_PENDSVSET = 1u << 28;
inline constexpr std::uint32_t AIRCR_SYSRESETREQ = 0x05FA0004u;

}  // namespace stm32f4
