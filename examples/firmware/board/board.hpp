// SPDX-License-Identifier: MIT
// The board interface of the board examples: what the control interrupt needs from the hardware,
// and nothing else. Two implementations: VirtualAxis (virtual_axis.hpp: the simulated ball-screw
// axis, advanced after each sample outside the control interrupt, so the example runs in QEMU)
// and Stm32Axis (stm32f4_axis.hpp: encoder timer, DAC and a microsecond timer on a real STM32F4).
//
// Positions are what the hardware gives: counter registers that wrap (ptp::EncoderCounter
// extends them); commands are integers (the DAC's): nothing here is a double.
#pragma once

#include <concepts>
#include <cstdint>

namespace board {

/// One reading of the axis' position counters. A failed sensor says so (the laser's signal
/// status bit): the controller's SensorGuard decides (ptp::PositionLoop::step_guarded).
struct Counters {
  std::uint16_t table;  ///< the load's counter (paper 2: the laser interferometer, 1.24 nm)
  std::uint16_t motor;  ///< the drive side's counter (the motor encoder): its difference is the velocity
  bool table_valid;     ///< the table sensor's signal is good
};

template <class B>
concept Board = requires(B b, const B cb, std::int32_t microamps) {
  { b.read_counters() } -> std::same_as<Counters>;       // at the start of a sample
  { b.write_command(microamps) } -> std::same_as<void>;  // the drive command, uA
  { b.disable() } -> std::same_as<void>;                 // safe state: no current until reset
  { cb.now_us() } -> std::same_as<std::uint32_t>;        // free-running microseconds
};

}  // namespace board
