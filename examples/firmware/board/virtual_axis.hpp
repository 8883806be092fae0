// SPDX-License-Identifier: MIT
// The virtual boards. VirtualAxis: ptp's simulated X ball-screw axis (LuGre friction, nut mode) stepped
// inside the control interrupt, so fw_board runs on QEMU exactly as on a board: the interrupt reads the
// sensors, computes and writes the command, and the write advances the plant by one period.
// A sensor fault can be injected: from a chosen sample on the table sensor reads NaN.
#pragma once

#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cstdint>
#include <limits>

#include "board.hpp"

namespace board {

class VirtualAxis {
 public:
  explicit VirtualAxis(double period_us) noexcept : period_us_(period_us) {}
  /// The X axis of paper 2 (or, with y_axis, the Y axis its step I runs on).
  ptp::Status configure(bool y_axis = false) noexcept {
    auto p = y_axis ? ptp::sim::BallScrewParams::y_axis() : ptp::sim::BallScrewParams::x_axis();
    p.current_limit = 6.0;
    return plant_.set_params(p);
  }
  [[nodiscard]] Positions read_positions() const noexcept {
    const double table =
        samples_ >= fault_at_ ? std::numeric_limits<double>::quiet_NaN() : plant_.laser() * 1e6;
    return {table, plant_.motor_position_measured() * 1e6};
  }
  void write_command(float amps) noexcept {
    command_ = disabled_ ? 0.0f : amps;
    (void)plant_.step(static_cast<double>(command_));
    ++samples_;
  }
  void disable() noexcept {
    disabled_ = true;
    command_ = 0.0f;
  }
  /// At rest with the table at x_um (the start of a contour).
  void reset_to(double x_um) noexcept { plant_.reset(x_um * 1e-6); }
  [[nodiscard]] std::uint32_t now_us() const noexcept {
    return static_cast<std::uint32_t>(static_cast<double>(samples_) * period_us_);
  }

  // --- for the test ---
  void inject_sensor_fault_at(std::uint32_t sample) noexcept { fault_at_ = sample; }
  [[nodiscard]] std::uint32_t samples() const noexcept { return samples_; }
  [[nodiscard]] bool disabled() const noexcept { return disabled_; }
  [[nodiscard]] float last_command() const noexcept { return command_; }
  [[nodiscard]] double table_um() const noexcept { return plant_.laser() * 1e6; }

 private:
  ptp::sim::BallScrew plant_;
  double period_us_;
  std::uint32_t samples_{0};
  std::uint32_t fault_at_{std::numeric_limits<std::uint32_t>::max()};
  float command_{0.0f};
  bool disabled_{false};
};
static_assert(Board<VirtualAxis>);

/// Paper 1's linear stage as a board (fw_board_ilc): positions in um (one encoder for both),
/// the command in the drive's unit (paper 1: 1/32768 of full scale per count). A repetitive
/// point-to-point task: return_to(x0) puts the stage back at the start of each repetition.
class VirtualStage {
 public:
  static constexpr double command_unit = 1.0 / 32768.0;
  explicit VirtualStage(double period_us) noexcept : period_us_(period_us) {}
  /// The libm-free plant (no random force) of the firmware examples: comparable with the host.
  ptp::Status configure() noexcept {
    ptp::sim::LinearStageParams p;
    p.disturbance = ptp::sim::DisturbanceParams{};
    return plant_.set_params(p);
  }
  [[nodiscard]] Positions read_positions() const noexcept {
    const double x = plant_.measured() * 1e6;
    return {x, x};
  }
  void write_command(float u) noexcept {
    (void)plant_.step(disabled_ ? 0.0 : static_cast<double>(u) * command_unit);
    ++samples_;
  }
  void disable() noexcept { disabled_ = true; }
  [[nodiscard]] std::uint32_t now_us() const noexcept {
    return static_cast<std::uint32_t>(static_cast<double>(samples_) * period_us_);
  }
  void return_to(double x0_m) noexcept { plant_.reset(x0_m); }

 private:
  ptp::sim::LinearStage plant_;
  double period_us_;
  std::uint32_t samples_{0};
  bool disabled_{false};
};
static_assert(Board<VirtualStage>);

}  // namespace board
