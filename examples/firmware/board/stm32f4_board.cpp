// SPDX-License-Identifier: MIT
// STM32F405 board support for the board examples (see stm32f4_board.hpp).
#include "stm32f4_board.hpp"

#include <array>

#include "../support/platform.hpp"
#include "stm32f4_regs.hpp"

extern "C" void Default_IRQHandler() {
  fw::write("unexpected interrupt\n");
  fw::exit(4);
}

namespace {
// STM32F405: 82 external interrupts after the 16 core vectors (the kit's startup.cpp); TIM2 is number 28.
using Handler = void (*)();
constexpr std::array<Handler, 82> irq_table() {
  std::array<Handler, 82> t{};
  for (auto& h : t) h = Default_IRQHandler;
  t[stm32f4::TIM2_IRQn] = TIM2_IRQHandler;
  return t;
}
__attribute__((section(".vectors_irq"), used)) const std::array<Handler, 82> g_irq_vectors = irq_table();
}  // namespace

void board::usart_init() noexcept {
  using namespace stm32f4;
  modify(RCC_AHB1ENR, 0u, 1u << 0);                                       // GPIOA
  modify(RCC_APB2ENR, 0u, 1u << 4);                                       // USART1
  modify(GPIOA_MODER, (3u << 18) | (3u << 20), (2u << 18) | (2u << 20));  // PA9, PA10: AF
  modify(GPIOA_AFRH, (0xFu << 4) | (0xFu << 8), (7u << 4) | (7u << 8));   // AF7
  reg(USART1_BRR) = 0x2D9u;                                               // 115200 baud at 84 MHz APB2
  reg(USART1_CR1) = (1u << 13) | (1u << 3) | (1u << 2);                   // UE, TE, RE
}

void board::log_usart_init() noexcept {
  using namespace stm32f4;
  modify(RCC_AHB1ENR, 0u, 1u << 0);                                        // GPIOA
  modify(RCC_APB1ENR, 0u, 1u << 17);                                       // USART2
  modify(GPIOA_MODER, (3u << 4) | (3u << 6), (2u << 4) | (2u << 6));       // PA2, PA3: AF
  modify(GPIOA_AFRL, (0xFu << 8) | (0xFu << 12), (7u << 8) | (7u << 12));  // AF7
  reg(USART2_BRR) = 0x16Du;                                                // 115200 baud at 42 MHz APB1
  reg(USART2_CR1) = (1u << 13) | (1u << 3);                                // UE, TE
}

void board::log_send(const std::uint8_t* bytes, std::size_t n) noexcept {
  using namespace stm32f4;
  for (std::size_t i = 0; i < n; ++i) {
    while ((reg(USART2_SR) & USART_SR_TXE) == 0u) {
    }
    reg(USART2_DR) = bytes[i];
  }
}

void board::control_timer_start(std::uint32_t period_us) noexcept {
  using namespace stm32f4;
  modify(RCC_APB1ENR, 0u, (1u << 0) | (1u << 3));  // TIM2, TIM5
  reg(NVIC_ISER0) = 1u << TIM2_IRQn;
#if defined(PTP_BOARD_REAL)
  // the real chip: 84 MHz timer clock (APB1 x 2)
  TIM5.PSC() = 83u;  // 1 MHz
  TIM5.ARR() = 0xFFFFFFFFu;
  TIM5.EGR() = TIM_EGR_UG;
  TIM2.PSC() = 0;
  TIM2.ARR() = 84u * period_us - 1u;
  TIM2.EGR() = TIM_EGR_UG;
  TIM2.SR() = 0;
#else
  // QEMU 7.2 clocks TIM2..5 at 1 GHz and adds the time of the last PSC/CNT/EGR write to every
  // period: never write those; ARR in ns gives an exact rate (docs/firmware.md)
  TIM5.ARR() = 0xFFFFFFFFu;
  TIM2.ARR() = 1000u * period_us;
#endif
  TIM5.CR1() = TIM_CR1_CEN;
  TIM2.DIER() = TIM_DIER_UIE;
  TIM2.CR1() = TIM_CR1_CEN;
}

void board::control_timer_stop() noexcept {
  stm32f4::TIM2.CR1() = 0;
  stm32f4::TIM2.DIER() = 0;
}

std::uint32_t board::clock() noexcept { return stm32f4::TIM5.CNT(); }

namespace {
struct Deferred {
  void (*fn)(void*);
  void* ctx;
};
std::array<Deferred, 4> g_deferred{};
std::size_t g_deferred_n = 0;
}  // namespace

void board::on_each_sample(void (*fn)(void*), void* ctx) noexcept {
  if (g_deferred_n < g_deferred.size()) g_deferred[g_deferred_n++] = {fn, ctx};
}
void board::request_deferred() noexcept { stm32f4::reg(stm32f4::SCB_ICSR) = stm32f4::ICSR_PENDSVSET; }
extern "C" void PendSV_Handler() {
  for (std::size_t i = 0; i < g_deferred_n; ++i) g_deferred[i].fn(g_deferred[i].ctx);
}

void board::usart_send(const std::uint8_t* bytes, std::size_t n) noexcept {
  using namespace stm32f4;
  for (std::size_t i = 0; i < n; ++i) {
    while ((reg(USART1_SR) & USART_SR_TXE) == 0u) {
    }
    reg(USART1_DR) = bytes[i];
  }
}

// Text over USART1; exit by a system reset request (QEMU with -no-reboot then quits).
void fw::write(const char* s) noexcept {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;
  board::usart_send(reinterpret_cast<const std::uint8_t*>(s), n);
}
void fw::exit(int code) noexcept {
  fw::metric("exit", code);
  stm32f4::reg(stm32f4::SCB_AIRCR) = stm32f4::AIRCR_SYSRESETREQ;
  for (;;) {
  }
}
