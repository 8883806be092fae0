// SPDX-License-Identifier: MIT
// The STM32F405 board support of the board examples (fw_board, fw_board_ilc): USART1 text output
// (fw::write), the exit by a system reset request (fw::exit), the interrupt vector table with
// TIM2, and the control timer. The example defines TIM2_IRQHandler, its control interrupt.
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" void TIM2_IRQHandler();

namespace board {

void usart_init() noexcept;
/// Bytes over USART1 (ptp::log frames beside fw::write's text: fw_board_log, fw_board_frf).
void usart_send(const std::uint8_t* bytes, std::size_t n) noexcept;
/// USART2, a second channel for binary log frames (ptp/runtime/log_frame.hpp) beside USART1's text
/// (QEMU: the second -serial).
void log_usart_init() noexcept;
void log_send(const std::uint8_t* bytes, std::size_t n) noexcept;
/// TIM2's update interrupt every `period_us` (QEMU: the workaround sequence; the real chip, with
/// PTP_BOARD_REAL: PSC/ARR for its 84 MHz timer clock). Also starts TIM5 as a free-running clock.
void control_timer_start(std::uint32_t period_us) noexcept;
void control_timer_stop() noexcept;
/// TIM5's count: nanoseconds of QEMU's virtual time (instructions, with -icount shift=0), or
/// microseconds on the real chip (prescaler 83).
[[nodiscard]] std::uint32_t clock() noexcept;

/// The virtual boards' plants (virtual_axis.hpp) advance after each sample, in PendSV: at the
/// priority of TIM2, so the plant's period ends before the next control sample reads it, and
/// outside the control interrupt's code. `fn(ctx)` is called once per PendSV (up to 4 plants).
void on_each_sample(void (*fn)(void*), void* ctx) noexcept;
/// Pend PendSV (one store to the SCB's ICSR): the registered plants advance after the interrupt.
void request_deferred() noexcept;

}  // namespace board
