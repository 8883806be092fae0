// SPDX-License-Identifier: MIT
// The board interface of fw_board: what the control interrupt needs from the hardware, and
// nothing else. Two implementations: VirtualAxis (virtual_axis.hpp: the simulated ball-screw
// axis stepped inside the same interrupt, so the example runs in QEMU) and Stm32Axis
// (stm32f4_axis.hpp: encoder timer, DAC and a microsecond timer on a real STM32F4).
#pragma once

#include <concepts>
#include <cstdint>

namespace board {

/// One reading of the axis' position sensors, in um. A failed sensor may read NaN, Inf or an
/// absurd value: the controller's SensorGuard decides (ptp::NctfController::step_guarded).
struct Positions {
  double table_um;  ///< the load (paper 2: the laser interferometer)
  double motor_um;  ///< the drive side (the motor encoder): its difference is the velocity
};

template <class B>
concept Board = requires(B b, const B cb, float amps) {
  { b.read_positions() } -> std::same_as<Positions>;  // at the start of a sample
  { b.write_command(amps) } -> std::same_as<void>;    // the drive command (A, or the drive's unit)
  { b.disable() } -> std::same_as<void>;              // safe state: no current until reset
  { cb.now_us() } -> std::same_as<std::uint32_t>;     // free-running microseconds
};

}  // namespace board
